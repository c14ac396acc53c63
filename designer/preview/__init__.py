"""The ZMP preview kick (paper sections V.B and V.C): Kajita's preview controller
(:mod:`.control`), the boundary condition of eq. 15 (:mod:`.boundary`), the switches between the
walk and the preview controller (:mod:`.handover`), a preview kick file's plan (:mod:`.kick`),
its motion from a standing start (:mod:`.motion`) and the paper's Figure 6 (:mod:`.figure`).

May import: designer's base modules (errors, cache, frames), the kick (:mod:`designer.kick`),
the robot (:mod:`designer.robot`), the motion (:mod:`designer.motion`) and the walk
(:mod:`designer.walk`); :mod:`.motion` and :mod:`.figure` also the hybrid controller
(:mod:`designer.preview.hybrid`), which itself builds on :mod:`.kick` and :mod:`.handover`:
no module cycle, but the two packages import each other (issue 20 wants one direction)."""
