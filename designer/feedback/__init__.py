"""A controller's feedback from the robot's sensors, free of any simulator: what a controller
reads and is (:mod:`.protocol`: the ``SensorSample`` and ``Controller`` protocols), the IMU
feedback channels of the gyro stabiliser (:mod:`.stabilizer`, the platform's ``[stabilizer]``
table) and the torso tilt estimate from gyro and accelerometer (:mod:`.tilt`). The walk
(:mod:`designer.walk.controller`) and the kick controllers (:mod:`designer.preview.hybrid`,
:mod:`designer.controllers`) build on them; the simulation loop (:mod:`designer.sim.loop`) steps
a ``Controller``.

May import: designer's base modules (errors, frames) and the robot (:mod:`designer.robot`: the
stabiliser's gains); not the motion, the walk, the preview, the controllers or the simulator."""
