"""The ZMP preview kick in the walk (paper section V): Kajita's preview controller
(:mod:`.control`), the boundary condition of eq. 15 (:mod:`.boundary`), the switches between the
walk and the preview controller (:mod:`.handover`), a preview kick file's plan
(:mod:`.kick_plan`), the hybrid walk → preview kick → walk controller that plays it
(:mod:`.hybrid`), the torso's posture feedback it adds from the strike on (:mod:`.posture`),
its motion from a standing start (:mod:`.standing_motion`) and the paper's
Figure 6 (:mod:`.figure`).

May import: designer's base modules (errors, cache, frames), the kick (:mod:`designer.kick`),
the robot (:mod:`designer.robot`), the motion (:mod:`designer.motion`), the feedback
(:mod:`designer.feedback`) and the walk (:mod:`designer.walk`); not the controllers or the
simulator."""
