"""The kick's base types, below both the kick file format (:mod:`designer.kickfile`) and the
robot model (:mod:`designer.robot.platform`): a pose and the name rule (:mod:`.model`), and a
walk-kick's step sequence as a kick file holds it (:mod:`.walk_spec`).

May import: the standard library, pydantic and :mod:`designer.errors`; nothing else of
``designer`` (the robot, the walk and the file format all build on it)."""
