"""The kick's motion: the elements' interpolation profiles (:mod:`.interpolate`), the sampled
trajectory with both legs' IK, the COM and the cart-table ZMP (:mod:`.trajectory`), the
multibody ZMP (:mod:`.zmp`) and which element is a kick's strike (:mod:`.strike`).

May import: designer's base modules (errors, limits, cache, frames), the kick
(:mod:`designer.kick`) and the robot (:mod:`designer.robot`); not the walk, the preview, the
controllers or the simulator."""
