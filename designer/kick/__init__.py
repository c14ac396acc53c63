"""The kick: a pose and the name rule (:mod:`.model`), a walk-kick's step sequence as a kick file
holds it (:mod:`.walk_spec`), the kick file format with its load and save (:mod:`.io`), a kick's
mirror image (:mod:`.mirror`), the differences between two kicks (:mod:`.diff`) and which kick
types have a controller (:mod:`.playable`). Below the robot model (:mod:`designer.robot`
takes its pose and name rule from :mod:`.model`).

May import: the standard library, pydantic and designer's base modules (errors, files); nothing
else of ``designer`` (the robot, the motion, the walk and the simulator all build on it)."""
