"""Validation of a kick file against its robot: the report and the rules per kick type, with
the dispatch from a file or its bytes (:mod:`.report`), the checks of a generated trajectory every
kick type's rule shares (:mod:`.trajectory_checks`: reach, coupled joints, speed, collisions),
support polygons and margins (:mod:`.support_polygon`) and a preview kick's own rule
(:mod:`.preview_rules`). A walk-kick's rule is the walk's
(:func:`designer.walk.kick_motion.check_walk_kick`).

May import: designer's base modules, the kick, the robot, the motion, the walk and the preview
(:mod:`designer.kick`, :mod:`designer.robot`, :mod:`designer.motion`, :mod:`designer.walk`,
:mod:`designer.preview`); not the controllers, nor the simulator."""
