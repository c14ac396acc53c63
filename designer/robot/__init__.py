"""The robot: a platform's model and limits read from its folder (:mod:`.platform`), the files
its MJCF model reads (:mod:`.mjcf_files`), the robot's own joint names and servo units
(:mod:`.joint_map`), the legs' inverse kinematics (:mod:`.ik`) and its position servos without a
simulator (:mod:`.servo_line`: gains, torque and speed limits per actuator).

May import: designer's base modules (errors, files, cache, frames) and the kick's base types
(:mod:`designer.kick.model`); nothing above (no kick file format, motion, walk or simulator)."""
