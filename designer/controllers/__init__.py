"""The kick controllers, free of any simulator: the stationary kick controller
(:mod:`.stationary`, with its sag compensation and IK sensitivity, and its support leg's gyro
gains derived from the model in :mod:`.stabilizer_gains`) and the approach controllers
that walk to a ball and kick with each of the three kick types (:mod:`.approach`). What a
controller reads and is, the stabiliser and the tilt estimate are in :mod:`designer.feedback`;
the walk's controller in :mod:`designer.walk`, the hybrid walk → preview kick → walk controller
in :mod:`designer.preview.hybrid`.

May import: designer's base modules, the robot model, the kick file format, trajectories, the
feedback, the walk and the preview; not :mod:`designer.sim` (tests/controllers/test_stationary.py
checks it transitively)."""
