"""The simulated kick scene: a robot platform, its playing surface and its ball.

Built with :class:`mujoco.MjSpec` from the platform's ``model.xml``: a ground plane (the stance
frame of :mod:`designer.frames`: origin midway between the feet, x forward, y left, z up), the
robot's ball and surface (records of ``robots/balls.toml`` and ``robots/surfaces.toml``,
:mod:`designer.robot.playing_field`), and contact parameters derived from their figures
(``designer/sim/README.md``). The robot starts at its stance pose (the
first sample of the kick's trajectory), is let settle, and the ball is then put at rest in front
of the kick foot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..cache import RobotCache, freeze
from ..errors import PlatformError
from ..frames import FloatArray, matrix_to_wxyz, pose_to_transform
from ..robot.platform import Robot
from ..robot.playing_field import Ball, Surface, contact_solref

# The contact model (designer/sim/README.md, "The ball and the surface"). The ball's rolling
# resistance is not MuJoCo's rolling friction (a soft constraint whose deceleration fades at low
# speed in the default pyramidal cone; the elliptic cone holds it but changes the feet's contacts
# the walk was fitted under): designer.sim.loop.rolling_resistance applies it as a torque.
CONTACT_IMPEDANCE = 0.95
"""solimp's constant d of the ball's contacts: a linear spring-damper
(:func:`designer.robot.playing_field.contact_solref`)."""
BALL_SOLIMP = (CONTACT_IMPEDANCE, CONTACT_IMPEDANCE, 0.001, 0.5, 2.0)
TIMESTEP_S = 0.001  # s; ball contacts step IMPACT_SUBSTEPS times finer (designer/sim/loop.py)
SETTLE_S = 0.6

FLOOR = "floor"
BALL = "ball"
BALL_CONTACT = "ball_contact"
"""The scene's contact sensor: how many of the ball's contacts are with the robot (MuJoCo's
``contact`` sensor, ``found``) after every physics step: the loop reads the contact list only
after a step it counts one in (:class:`designer.sim.loop.Loop`)."""


@dataclass(frozen=True)
class SceneIndex:
    """Addresses into a compiled scene (indices into MjModel / MjData arrays).

    ``joint_qpos``/``joint_dof`` follow ``robot.joint_names``; ``act_of_joint[i]`` is the
    actuator driving joint ``i``; ``robot_geoms`` are the robot's collision geoms.
    """

    torso_body: int
    torso_site: int
    imu_site: int
    sole_sites: dict[str, int]
    ball_body: int
    ball_geom: int
    ball_qpos: int
    ball_dof: int
    floor_geom: int
    ball_contact_adr: int
    joint_qpos: np.ndarray
    joint_dof: np.ndarray
    act_of_joint: np.ndarray
    robot_geoms: np.ndarray
    foot_geoms: dict[str, np.ndarray]
    gyro_adr: int
    accel_adr: int
    quat_adr: int


def _add_visuals(spec: mujoco.MjSpec) -> None:
    tex = spec.add_texture()
    tex.name = "turf"
    tex.type = mujoco.mjtTexture.mjTEXTURE_2D
    tex.builtin = mujoco.mjtBuiltin.mjBUILTIN_CHECKER
    tex.rgb1 = [0.16, 0.45, 0.18]
    tex.rgb2 = [0.13, 0.40, 0.15]
    tex.width = 256
    tex.height = 256
    mat = spec.add_material()
    mat.name = "turf"
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "turf"
    mat.texrepeat = [20, 20]
    mat.texuniform = True
    light = spec.worldbody.add_light()
    light.name = "sun"
    light.pos = [0.5, -1.0, 3.0]
    light.dir = [-0.15, 0.3, -1.0]
    light.diffuse = [0.8, 0.8, 0.8]
    light.castshadow = True
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]


def ball_restitution(ball: Ball, surface: Surface) -> tuple[float, float]:
    """The ball's coefficient of restitution against the robot (its own, on a rigid surface)
    and against the ground (the surface's figure for it when there is one, else its own)."""
    on_ground = surface.ball_restitution or ball.restitution
    return ball.restitution.nominal, on_ground.nominal


def add_field(spec: mujoco.MjSpec, ball: Ball, surface: Surface) -> None:
    """Add the playing surface (a plane), ``ball`` at x = 1 m and their contact pair to
    ``spec``. The floor's priority makes ``surface``'s friction govern the feet; the ball's its
    contacts with the robot (``ball``'s restitution and contact time). Sliding and torsional
    friction only (condim 4): the rolling resistance is a torque (``loop.rolling_resistance``)."""
    spec.option.timestep = TIMESTEP_S
    _add_visuals(spec)
    mu = surface.sliding_friction.nominal
    tor = surface.torsional_friction_m
    floor = spec.worldbody.add_geom()
    floor.name = FLOOR
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [25.0, 25.0, 0.05]
    floor.friction = [mu, tor, 0.0001]
    floor.priority = 1
    floor.material = "turf"
    radius = ball.radius_m
    e_robot, e_ground = ball_restitution(ball, surface)
    contact_time = ball.contact_time_s.nominal
    body = spec.worldbody.add_body()
    body.name = BALL
    body.pos = [1.0, 0.0, radius]
    body.add_freejoint().name = BALL
    geom = body.add_geom()
    geom.name = BALL
    geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
    geom.size = [radius, 0.0, 0.0]
    geom.mass = ball.mass_kg
    if ball.construction == "shell":
        geom.typeinertia = mujoco.mjtGeomInertia.mjINERTIA_SHELL
    geom.rgba = [1.0, 0.45, 0.05, 1.0]
    geom.condim = 4
    geom.friction = [mu, tor, 0.0]
    geom.solref = list(contact_solref(e_robot, contact_time, CONTACT_IMPEDANCE))
    geom.solimp = list(BALL_SOLIMP)
    geom.priority = 2  # the ball's parameters govern its contacts with the robot
    pair = spec.add_pair()
    pair.geomname1 = BALL
    pair.geomname2 = FLOOR
    pair.condim = 4
    pair.friction = [mu, mu, tor, 0.0, 0.0]
    pair.solref = list(contact_solref(e_ground, contact_time, CONTACT_IMPEDANCE))
    pair.solimp = list(BALL_SOLIMP)


def field_spec(ball: Ball, surface: Surface) -> mujoco.MjSpec:
    """The field alone: the surface and the ball, the same contact parameters as the robot's
    scene."""
    spec = mujoco.MjSpec()
    add_field(spec, ball, surface)
    return spec


def add_ball_contact_sensor(spec: mujoco.MjSpec, robot: Robot) -> None:
    """Add :data:`BALL_CONTACT` to ``spec`` (before the ball is added): the number of contacts
    between the ball's geom and the robot's bodies (the subtree of its one root body)."""
    roots = spec.worldbody.bodies
    if len(roots) != 1:
        raise PlatformError(
            f"{robot.model_path}: the robot must hang from one root body, found"
            f" {len(roots)} ({', '.join(b.name for b in roots)})"
        )
    sensor = spec.add_sensor()
    sensor.name = BALL_CONTACT
    sensor.type = mujoco.mjtSensor.mjSENS_CONTACT
    sensor.objtype = mujoco.mjtObj.mjOBJ_GEOM
    sensor.objname = BALL
    sensor.reftype = mujoco.mjtObj.mjOBJ_XBODY  # the root's subtree: every robot body
    sensor.refname = roots[0].name
    sensor.intprm[0] = 1 << int(mujoco.mjtConDataField.mjCONDATA_FOUND)
    sensor.intprm[2] = 1  # one value: the count


def build_spec(robot: Robot) -> mujoco.MjSpec:
    """The scene's :class:`mujoco.MjSpec`: platform model + turf + ball (not yet placed) + the
    ball's contact sensor (:data:`BALL_CONTACT`)."""
    spec = robot.model_spec()
    add_ball_contact_sensor(spec, robot)
    add_field(spec, robot.ball, robot.surface)
    return spec


def _index(model: mujoco.MjModel, robot: Robot) -> SceneIndex:
    def nid(kind: mujoco.mjtObj, name: str) -> int:
        i = mujoco.mj_name2id(model, kind, name)
        if i < 0:
            what = mujoco.mju_type2Str(kind)
            raise PlatformError(f"{robot.model_path}: the scene needs a {what} named {name!r}")
        return i

    J, B, G, S = (
        mujoco.mjtObj.mjOBJ_JOINT,
        mujoco.mjtObj.mjOBJ_BODY,
        mujoco.mjtObj.mjOBJ_GEOM,
        mujoco.mjtObj.mjOBJ_SITE,
    )
    jids = np.array([nid(J, n) for n in robot.joint_names])
    act_joint = model.actuator_trnid[:, 0]
    act_of_joint = np.array([int(np.flatnonzero(act_joint == j)[0]) for j in jids])
    ball_body = nid(B, BALL)
    floor = nid(G, FLOOR)
    geoms = np.arange(model.ngeom)
    collide = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
    robot_geoms = geoms[collide & (model.geom_bodyid != ball_body) & (model.geom_bodyid != 0)]
    sole_sites = {side: nid(S, f"{side}_sole") for side in ("left", "right")}
    feet = {}
    for side, site in sole_sites.items():
        body = model.site_bodyid[site]
        feet[side] = robot_geoms[model.geom_bodyid[robot_geoms] == body]

    def sensor(name: str) -> int:
        return int(model.sensor_adr[nid(mujoco.mjtObj.mjOBJ_SENSOR, name)])

    ball_joint = nid(J, BALL)
    return SceneIndex(
        torso_body=nid(B, "torso"),
        torso_site=nid(S, "torso"),
        imu_site=nid(S, "imu"),
        sole_sites=sole_sites,
        ball_body=ball_body,
        ball_geom=nid(G, BALL),
        ball_qpos=int(model.jnt_qposadr[ball_joint]),
        ball_dof=int(model.jnt_dofadr[ball_joint]),
        floor_geom=floor,
        ball_contact_adr=sensor(BALL_CONTACT),
        joint_qpos=model.jnt_qposadr[jids].copy(),
        joint_dof=model.jnt_dofadr[jids].copy(),
        act_of_joint=act_of_joint,
        robot_geoms=robot_geoms,
        foot_geoms=feet,
        gyro_adr=sensor("imu_gyro"),
        accel_adr=sensor("imu_accel"),
        quat_adr=sensor("imu_quat"),
    )


@dataclass(frozen=True)
class Scene:
    """A compiled scene template: ``model`` must be copied before a run changes it."""

    robot: Robot
    model: mujoco.MjModel
    index: SceneIndex
    field: mujoco.MjModel  # turf and ball only: the ball's roll once the robot is out of play

    @property
    def ball_radius(self) -> float:
        return float(self.model.geom_size[self.index.ball_geom, 0])

    def new_model(self) -> mujoco.MjModel:
        """A private copy of the model, for per-trial changes (masses, gains, friction)."""
        return self.model.__copy__()


SCENE_CACHE_ROBOTS = 8
"""Robots whose compiled scene is kept (least recently used first out)."""

_SCENES: RobotCache[Scene] = RobotCache("scenes", 1, SCENE_CACHE_ROBOTS)
_SHARED_OPTIONS = (
    "timestep",
    "integrator",
    "cone",
    "solver",
    "iterations",
    "ls_iterations",
    "tolerance",
    "ls_tolerance",
    "impratio",
    "noslip_iterations",
    "gravity",
    "disableflags",
    "enableflags",
    "o_margin",
    "o_solref",
    "o_solimp",
    "o_friction",
)


def _build_scene(robot: Robot) -> Scene:
    model = build_spec(robot).compile()
    field = field_spec(robot.ball, robot.surface).compile()
    for name in _SHARED_OPTIONS:  # the robot's model may choose its integrator and solver
        setattr(field.opt, name, getattr(model.opt, name))
    return Scene(robot=robot, model=model, index=freeze(_index(model, robot)), field=field)


def scene_for(robot: Robot) -> Scene:
    """The cached scene of ``robot`` (keyed by :attr:`designer.robot.platform.Robot.key`, built
    once, thread-safe); its index arrays are read-only, its models are copied by each run."""
    return _SCENES.get(robot, lambda: _build_scene(robot))


def place_robot(
    scene: Scene, model: mujoco.MjModel, data: mujoco.MjData, torso_pose: FloatArray, q: FloatArray
) -> None:
    """Put the torso at ``torso_pose`` (x, y, z, roll, pitch, yaw; m, rad, stance frame) and the
    joints at ``q`` (rad, ``robot.joint_names`` order), at rest."""
    T = pose_to_transform(np.asarray(torso_pose, dtype=float))
    data.qpos[:3] = T[:3, 3]
    data.qpos[3:7] = matrix_to_wxyz(T[:3, :3])
    data.qpos[scene.index.joint_qpos] = q
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)


def sighted_pose(index: SceneIndex, data: mujoco.MjData, body: str) -> tuple[float, float, float]:
    """The planar pose (x, y m, yaw rad; world frame) of what an approach sights the ball from:
    ``"torso"`` (the torso site, the torso body's yaw) or a side's sole site."""
    if body == "torso":
        site, R = index.torso_site, data.xmat[index.torso_body]
    else:
        site = index.sole_sites[body]
        R = data.site_xmat[site]
    return (float(data.site_xpos[site][0]), float(data.site_xpos[site][1]),
            math.atan2(float(R[3]), float(R[0])))  # fmt: skip


def toe_line(scene: Scene, data: mujoco.MjData, side: str) -> tuple[float, float]:
    """World x of the ``side`` foot's front edge and y of its sole centre (m)."""
    site = scene.index.sole_sites[side]
    R = data.site_xmat[site].reshape(3, 3)
    poly = scene.robot.foot_polygon(side)
    corners = data.site_xpos[site][None, :2] + poly @ R[:2, :2].T
    return float(corners[:, 0].max()), float(data.site_xpos[site][1])


def place_ball(
    scene: Scene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    side: str,
    offset: tuple[float, float] = (0.0, 0.0),
    axis: tuple[float, float] = (1.0, 0.0),
) -> FloatArray:
    """Put the ball at rest on the ground touching the ``side`` foot's edge that faces ``axis``
    (the toe line for a front kick, the side of the foot for a side kick), shifted by
    ``offset`` (dx forward, dy left; m). Returns its centre (3,), m."""
    site = scene.index.sole_sites[side]
    R = data.site_xmat[site].reshape(3, 3)
    corners = data.site_xpos[site][None, :2] + scene.robot.foot_polygon(side) @ R[:2, :2].T
    centre_xy = data.site_xpos[site][:2].copy()
    u = np.asarray(axis, dtype=float)
    reach = float(((corners - centre_xy) @ u).max())
    r = scene.ball_radius
    xy = centre_xy + (reach + r) * u + np.asarray(offset, dtype=float)
    centre = np.array([xy[0], xy[1], r])
    a, d = scene.index.ball_qpos, scene.index.ball_dof
    data.qpos[a : a + 3] = centre
    data.qpos[a + 3 : a + 7] = (1.0, 0.0, 0.0, 0.0)
    data.qvel[d : d + 6] = 0.0
    mujoco.mj_forward(model, data)
    return centre


def put_ball(
    scene: Scene, model: mujoco.MjModel, data: mujoco.MjData, xy: tuple[float, float] | FloatArray
) -> None:
    """The ball at rest on the ground at ``xy`` (m, world frame), the scene recomputed."""
    a, d = scene.index.ball_qpos, scene.index.ball_dof
    data.qpos[a : a + 7] = (float(xy[0]), float(xy[1]), scene.ball_radius, 1.0, 0.0, 0.0, 0.0)
    data.qvel[d : d + 6] = 0.0
    mujoco.mj_forward(model, data)


@dataclass(frozen=True)
class Overlap:
    """The ball overlapping the robot: ``body`` the robot body of the geom it enters deepest,
    ``depth_m`` how deep (m, > 0)."""

    body: str
    depth_m: float


def ball_overlap(scene: Scene, model: mujoco.MjModel, data: mujoco.MjData) -> Overlap | None:
    """Where the ball overlaps a robot collision geom at ``data``'s positions (the last forward
    pass's; MuJoCo's signed ``mj_geomDistance``), None when it is clear of every one."""
    ix = scene.index
    deepest, geom = 0.0, -1
    for g in ix.robot_geoms.tolist():
        d = mujoco.mj_geomDistance(model, data, ix.ball_geom, g, 0.0, None)
        if d < deepest:
            deepest, geom = d, g
    if geom < 0:
        return None
    body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, int(model.geom_bodyid[geom]))
    return Overlap(body or f"body {int(model.geom_bodyid[geom])}", -deepest)


def park_ball(scene: Scene, data: mujoco.MjData) -> None:
    """Move the ball out of the way (3 m behind the robot), at rest."""
    a, d = scene.index.ball_qpos, scene.index.ball_dof
    data.qpos[a : a + 7] = (-3.0, 0.0, scene.ball_radius, 1.0, 0.0, 0.0, 0.0)
    data.qvel[d : d + 6] = 0.0
