"""The controllers, free of any simulator: what they read and are (:mod:`.protocol`: the
``SensorSample`` and ``Controller`` protocols), the stationary kick controller
(:mod:`.stationary`, with its sag compensation, IK sensitivity, tilt estimate and stabiliser),
the hybrid walk → preview kick → walk controller (:mod:`.hybrid`) and the approach controllers
that walk to a ball and kick (:mod:`.approach`).

May import: designer's base modules, the robot model, the kick file format, trajectories, the
walk and the preview modules, the servos' figures (:mod:`designer.robot.servo_line`); not
:mod:`designer.sim` (tests/test_stationary.py checks it transitively)."""
