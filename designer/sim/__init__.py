"""MuJoCo: the scene (:mod:`.world`), servos, sensors, the runs of a kick, the walk and the
play, recordings and renders, and the trials, pool and grids built on them (``README.md``).

May import: everything of ``designer`` below it (the kick file format, the robot model, the
walk, the controllers, the preview modules), MuJoCo; not :mod:`designer.commands` nor
``server``."""
