"""Zero-moment point models.

Cart-table (LIPM) ZMP of a centre-of-mass trajectory c(t)::

    p_xy = c_xy − c_z · c̈_xy / (c̈_z + g)

with accelerations by second-order finite differences over the samples. It lumps the whole mass
at the COM: a swing leg accelerating near the ground moves it as if that mass were at the COM's
height, so during a kick's strike it overstates the ZMP's excursion (by 3–12 cm on the shipped
kicks).

Multibody ZMP (:func:`multibody_zmp`): the same moment balance with the rate of the centroidal
angular momentum L_G (every body's own inertia and motion, pinocchio's model;
:mod:`designer.motion.centroidal` gives its formula, vectorised over the samples) added::

    p_x = c_x − (c_z · ṗ_x + L̇_y) / (ṗ_z + m·g)
    p_y = c_y − (c_z · ṗ_y − L̇_x) / (ṗ_z + m·g)

(ṗ the rate of the linear momentum, N; L̇ N·m, about the COM, world axes). It is the point of
the ground where the contact forces' horizontal moment vanishes: the centre of pressure a flat
foot needs, which must lie inside the support polygon for the foot not to roll over its edge.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..frames import FloatArray
from ..robot.platform import Robot
from .centroidal import body_tree, interval_momentum
from .legs_model import legs_configurations, thread_data

GRAVITY = 9.81  # m/s²


def cart_table_zmp(t: FloatArray, com: FloatArray) -> FloatArray:
    """ZMP (n, 2) on the ground (m) of the COM trajectory ``com`` (n, 3) sampled at ``t`` (s)."""
    if len(t) < 3:
        return com[:, :2].copy()
    dt = np.diff(t)
    # evenly sampled (every kick whose duration is a whole number of samples): numpy's uniform
    # stencil, the same figures as with the sample times at a third of the cost
    spacing: FloatArray | float = float(dt[0]) if np.ptp(dt) <= 1e-12 * dt[0] else t
    acc = np.gradient(
        np.gradient(com, spacing, axis=0, edge_order=2), spacing, axis=0, edge_order=2
    )
    return com[:, :2] - com[:, 2:3] * acc[:, :2] / (acc[:, 2:3] + GRAVITY)


def multibody_zmp(
    robot: Robot, t: FloatArray, configurations: FloatArray, com: FloatArray | None = None
) -> FloatArray:
    """Multibody ZMP (n, 2) on the ground, m, of pinocchio configurations (n, nq) of ``robot``
    (free flyer in the stance frame, z up) sampled at ``t`` (n,) s; see the module docstring.
    ``com`` (n, 3), m: the configurations' centre of mass when the caller has it (a generated
    trajectory's), else computed here (pinocchio, one call a sample).

    The centroidal momentum is taken at each interval's midpoint, vectorised over the samples
    (:func:`designer.motion.centroidal.interval_momentum`), and its rate at each sample is the
    difference of the two neighbouring midpoints' (second order); the first and last samples
    take their neighbour's rate. Fewer than three samples: the COM's ground projection. When
    every joint but the legs' stands at its stance angle (a kick), the momentum is that of the
    :func:`legs_model` (the same to rounding, from 12 joints)."""
    n = len(t)
    if com is None:
        model, data = robot.pin_model, thread_data(robot, robot.pin_model, "full")
        com = np.array([pin.centerOfMass(model, data, qi, False) for qi in configurations])
    if n < 3:
        return com[:, :2].copy()
    legs = legs_configurations(robot, configurations)
    if legs is not None:  # the other joints at the stance: the same momentum, 12 joints
        configurations = legs
    momentum = interval_momentum(body_tree(robot, legs is not None), t, configurations)
    dt = np.diff(t)
    rate = np.empty((n, 6))
    rate[1:-1] = np.diff(momentum, axis=0) / (0.5 * (dt[1:] + dt[:-1]))[:, None]
    rate[0], rate[-1] = rate[1], rate[-2]
    force_z = rate[:, 2] + robot.mass * GRAVITY
    px = com[:, 0] - (com[:, 2] * rate[:, 0] + rate[:, 4]) / force_z
    py = com[:, 1] - (com[:, 2] * rate[:, 1] - rate[:, 3]) / force_z
    return np.stack([px, py], axis=1)
