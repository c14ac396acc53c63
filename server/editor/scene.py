"""The 3D view of one tab: the robot drawn from its MuJoCo model, markers, foot path, gizmos,
the ghost robots (onion skin, the saved version, the kick compared) and the camera's views.

The viewer's world frame is the stance frame (:mod:`designer.frames`: origin on the ground
between the feet, x forward, y left, z up; metres). The robot is drawn with mjviser's
:class:`ViserMujocoScene` built on the tab's own ``client`` (its ``scene``/``atomic``/``flush``
are all mjviser uses), so every tab has its own robot. Where the platform has a mesh set
(:mod:`server.editor.meshes`), the robot is drawn with its meshes and the model's primitive geoms
(its collision shapes) are shown instead on request (:meth:`RobotView.show_collision`). Scene nodes
are created once (meshes included); edits only move existing handles. Quaternions here are
viser's (w, x, y, z); conversions go through :mod:`designer.frames`.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import mujoco
import numpy as np
import viser
from mjviser import ViserMujocoScene
from numpy.typing import ArrayLike

from designer.frames import (
    matrix_to_rpy,
    matrix_to_wxyz,
    pose_to_transform,
    rpy_to_wxyz,
    wxyz_to_matrix,
)
from designer.kick.io import BODIES, Element, Kick
from designer.kick.via import MAX_VIA
from designer.motion.strike import strike_axis
from designer.motion.trajectory import Trajectory
from designer.robot.platform import Robot
from designer.validate.support_polygon import support_polygon

from ..viser_adapter import remove_scene, show_geom_groups
from .camera import FRAME_DIRECTION, Preset, beside, preset_direction
from .gizmo_drag import DragStart, GizmoFrame, dragged_pose, gizmo_rotation
from .meshes import MESH_GROUP, PRIMITIVE_GROUP, model_to_draw
from .via_handles import ViaHandles, via_key

PATH_POINTS = 200
POLYGON_SEGMENTS = 12
GizmoCallback = Callable[[str, str, tuple[float, ...]], None]
ViaCallback = Callable[[int, str, tuple[float, ...] | None], None]
"""A via handle's event: its index, the phase (``start``, ``update``, ``end`` of a drag, or
``click`` on its dot, without a pose) and the pose dragged to (m, degrees)."""
COLORS = {
    "left_foot": (40, 120, 255),
    "torso": (250, 180, 30),
    "right_foot": (230, 50, 50),
}


def pose_to_viser(pose_deg: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """(positions m, wxyz) of kick-file poses ``[..., (x, y, z m; roll, pitch, yaw degrees)]``:
    ``[..., 3]`` and ``[..., 4]``."""
    p = np.asarray(pose_deg, dtype=float)
    return p[..., :3].copy(), rpy_to_wxyz(np.radians(p[..., 3:]))


def viser_to_pose(position: np.ndarray, wxyz: np.ndarray) -> tuple[float, ...]:
    """A kick-file pose (m, degrees) from a gizmo's position and wxyz quaternion."""
    R = wxyz_to_matrix(wxyz)
    rpy = np.degrees(matrix_to_rpy(R))
    return tuple(float(v) for v in (*np.asarray(position, dtype=float), *rpy))


@dataclass(frozen=True)
class Field:
    """A soccer field's markings (m): length and width inside the touch and goal lines, goal
    width and depth, goal area and penalty area (length × width), penalty mark (from the goal
    line), centre circle diameter, border strip and line width.

    From the leagues' rule books: the RoboCup Humanoid League Laws of the Game 2023/24, Law 1
    (KidSize and AdultSize tables) and the RoboCup Standard Platform League rules 2024, section
    1.1 (NAO)."""

    length: float
    width: float
    goal_width: float
    goal_depth: float
    goal_area: tuple[float, float]
    penalty_area: tuple[float, float]
    penalty_mark: float
    centre_circle: float
    border: float
    line: float = 0.05


FIELDS = {
    "kid": Field(9.0, 6.0, 2.6, 0.6, (1.0, 3.0), (2.0, 5.0), 1.5, 1.5, 1.0),
    "teen": Field(9.0, 6.0, 2.6, 0.6, (1.0, 3.0), (2.0, 5.0), 1.5, 1.5, 1.0),
    "adult": Field(14.0, 9.0, 2.6, 0.6, (1.0, 4.0), (3.0, 6.0), 2.1, 3.0, 1.0),
    "spl": Field(9.0, 6.0, 1.5, 0.5, (0.6, 2.2), (1.65, 4.0), 1.3, 1.5, 0.7),
}
"""The field of each platform size class
(:attr:`designer.robot.platform.PlatformSpec.size_class`)."""

TURF_COLOR = (60, 140, 70)
LINE_COLOR = (250, 250, 250)
BALL_COLOR = (255, 140, 0)
CIRCLE_SEGMENTS = 64


def field_of(robot: Robot) -> Field:
    """The field ``robot`` plays on (the KidSize field when its size class is unknown)."""
    return FIELDS.get(str(getattr(robot.spec, "size_class", "kid")), FIELDS["kid"])


def field_centre(field: Field) -> np.ndarray:
    """Where the field's centre lies in the stance frame (m): the robot stands on the penalty
    mark of the goal ahead of it (+x), facing it, as for a penalty kick."""
    return np.array([field.penalty_mark - field.length / 2, 0.0])


def field_lines(field: Field) -> np.ndarray:
    """The field's lines as segments (n, 2, 3) on the ground (stance frame, m): touch and goal
    lines, halfway line, centre circle and mark, goal and penalty areas, penalty marks, goals."""
    a, b = field.length / 2, field.width / 2
    segs: list[tuple[tuple[float, float], tuple[float, float]]] = []

    def rect(x0: float, y0: float, x1: float, y1: float) -> None:
        segs.extend(
            [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))]
        )

    def cross(x: float, y: float, half: float = 0.05) -> None:
        segs.extend([((x - half, y), (x + half, y)), ((x, y - half), (x, y + half))])

    rect(-a, -b, a, b)
    segs.append(((0.0, -b), (0.0, b)))
    cross(0.0, 0.0)
    r = field.centre_circle / 2
    angles = np.linspace(0.0, 2 * np.pi, CIRCLE_SEGMENTS + 1)
    for t0, t1 in itertools.pairwise(angles):
        segs.append(((r * np.cos(t0), r * np.sin(t0)), (r * np.cos(t1), r * np.sin(t1))))
    for sign in (1.0, -1.0):
        for depth, width in (field.goal_area, field.penalty_area):
            rect(sign * a, -width / 2, sign * (a - depth), width / 2)
        cross(sign * (a - field.penalty_mark), 0.0)
        rect(sign * a, -field.goal_width / 2, sign * (a + field.goal_depth), field.goal_width / 2)
    centre = field_centre(field)
    pts = np.array(segs, dtype=float) + centre
    return np.concatenate([pts, np.full((len(segs), 2, 1), 0.001)], axis=2)


def ball_at_kick(robot: Robot, kick: Kick, traj: Trajectory) -> np.ndarray:
    """The ball's centre (m, stance frame) where the simulation puts it: at rest on the ground,
    touching the kick foot's edge that faces the strike axis at the kick's start
    (:func:`designer.sim.world.place_ball`, with the foot at its planned start pose)."""
    side = kick.kick_foot
    pose = traj.pose(f"{side}_foot")[0]
    yaw = float(pose[5])
    R = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    corners = robot.foot_polygon(side) @ R.T
    u = np.asarray(strike_axis(kick), dtype=float)
    reach = float((corners @ u).max())
    r = robot.ball.diameter_m / 2
    xy = pose[:2] + (reach + r) * u
    return np.array([xy[0], xy[1], r])


def robot_height(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    """The top of the robot's geoms above the ground at ``data``'s pose (m; planes left out)."""
    body = model.geom_type != mujoco.mjtGeom.mjGEOM_PLANE
    if not body.any():
        return 0.0
    return float((data.geom_xpos[body, 2] + model.geom_rbound[body]).max())


def link_pairs(model: mujoco.MjModel) -> np.ndarray:
    """(parent, child) body ids (k, 2) of every link between two bodies of the robot (the world
    body and what hangs on it directly left out): a ghost robot's lines."""
    pairs = [(int(model.body_parentid[b]), b) for b in range(1, model.nbody)]
    return np.array([p for p in pairs if p[0] != 0], dtype=int).reshape(-1, 2)


def gizmo_bodies(choice: GizmoChoice, support: str, kick_foot: str) -> tuple[str, ...]:
    """The bodies whose gizmos are shown for ``choice`` in an element of ``support``: the
    moving foot (the one off the ground, the kick foot in double support), one body, or all."""
    if choice == "all":
        return BODIES
    if choice == "moving foot":
        moving = {"left": "right", "right": "left"}.get(support, kick_foot)
        return (f"{moving}_foot",)
    return (choice,)


SIM_OFFSET_LEGS = 2.0
"""The simulated robot stands this many leg lengths beside the preview (:func:`camera.beside`)."""
PARK_DEPTH_M = 100.0
GHOSTS = ("previous", "next", "saved", "compare")
"""The ghost robots: the neighbouring elements' end poses (onion skin), the saved version and the
kick compared with, each drawn as its links (lines between the bodies' origins)."""
GHOST_COLORS = {
    "previous": (20, 70, 255),
    "next": (255, 110, 0),
    "saved": (60, 60, 60),
    "compare": (0, 160, 160),
}
COMPARE_COLOR = GHOST_COLORS["compare"]
GizmoChoice = str
"""Which gizmos are shown: ``moving foot`` (the element's swing foot, the kick foot in double
support), a body of :data:`designer.kick.io.BODIES`, or ``all``."""


class RobotView:
    """The robot, COM/ZMP markers, support polygon, kick-foot path and gizmos of one tab."""

    def __init__(
        self,
        client: viser.ClientHandle,
        robot: Robot,
        on_gizmo: GizmoCallback,
        on_via: ViaCallback | None = None,
    ) -> None:
        self.client = client
        self.on_gizmo = on_gizmo
        self.on_via = on_via
        self._gizmos: dict[str, Any] = {}
        self._nodes: list[Any] = []
        self.robot: Robot | None = None
        self.mj: ViserMujocoScene | None = None
        self.sim_ball: Any = None
        self.sim_ball_radius = 0.0  # m, as drawn
        self.has_meshes = False
        self.collision_shown = False
        self.full_lighting = True
        self._follow: tuple[np.ndarray, np.ndarray] | None = None
        """While following: the camera's position and look-at point (m) when following began
        (the view :meth:`restore_view` returns to)."""
        self.gizmos_for: GizmoChoice = "moving foot"
        self.gizmo_frame: GizmoFrame = "world"
        self.snap = False
        self._placed: dict[str, tuple[float, ...]] = {}
        """Each gizmo's body pose (m, degrees) as last placed (via handles: :func:`via_key`)."""
        self._drags: dict[str, DragStart] = {}
        """The gizmos (and via handles) being dragged, from their drag's start."""
        self.via_selected: int | None = None
        """The via pose of the selected element picked (its dot drawn white), None if none."""
        self._framing: tuple[np.ndarray, float] = (np.zeros(3), 1.0)
        """The framing view's look-at point (m) and distance (m), from the last :meth:`frame`."""
        self.build(robot)

    # ------------------------------------------------------------------ construction

    def build(self, robot: Robot) -> None:
        """(Re)build every node for ``robot`` (only when the tab switches robot)."""
        for node in self._nodes:
            node.remove()
        self._nodes.clear()
        if self.mj is not None:
            remove_scene(self.mj)
        self.robot = robot
        # a copy of its own (mjviser rescales vis settings in place), with the meshes if any
        self.model, self.has_meshes = model_to_draw(robot)
        self.data = mujoco.MjData(self.model)
        with self.client.atomic():
            # env 0: the kinematic preview; env 1: the simulated robot, beside it (or parked)
            self.mj = ViserMujocoScene(self.client, self.model, num_envs=2)
            self._set_geom_groups()
            self._xpos = np.zeros((2, self.model.nbody, 3))
            self._xmat = np.tile(np.eye(3), (2, self.model.nbody, 1, 1))
            self.sim_offset = beside(SIM_OFFSET_LEGS * robot.leg_length)
            self._sim_hidden = True
            self._drawn: tuple[np.ndarray, np.ndarray] | None = None
            """The body poses (both robots) last sent to mjviser: the same again is not sent."""
            self.mj.camera_tracking_enabled = False
            site = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, "torso")
            local = np.eye(4)
            local[:3, :3] = wxyz_to_matrix(self.model.site_quat[site])
            local[:3, 3] = self.model.site_pos[site]
            self._site_to_body = np.linalg.inv(local)
            self._qadr = self.model.jnt_qposadr[1:]
            size = max(robot.leg_length, 0.1)
            self._add_markers(size)
            self._add_field(robot)
            self._add_ghosts(size)
            self._add_gizmos(size)

    def _add_markers(self, size: float) -> None:
        """The COM (and its ground point), the ZMP, the support polygon and the kick path,
        scaled to the robot's leg length ``size`` (m)."""
        scene = self.client.scene
        self.com = scene.add_icosphere(
            "/markers/com", radius=0.012 * size / 0.22, color=(255, 60, 200)
        )
        self.com_ground = scene.add_icosphere(
            "/markers/com_ground", radius=0.008 * size / 0.22, color=(255, 60, 200)
        )
        self.zmp = scene.add_icosphere(
            "/markers/zmp", radius=0.008 * size / 0.22, color=(20, 200, 80)
        )
        self.polygon = scene.add_line_segments(
            "/markers/support",
            np.zeros((POLYGON_SEGMENTS, 2, 3)),
            colors=(20, 200, 80),
            thickness=3.0,
            thickness_units="screen",
        )
        self.path = scene.add_line_segments(
            "/markers/kick_path",
            np.zeros((PATH_POINTS - 1, 2, 3)),
            colors=(230, 50, 50),
            thickness=2.0,
            thickness_units="screen",
        )
        self.via_path = scene.add_line_segments(
            "/markers/via_path",
            np.zeros((PATH_POINTS - 1, 2, 3)),
            colors=COLORS["torso"],
            thickness=2.0,
            thickness_units="screen",
            visible=False,
        )
        self._nodes += [self.com, self.com_ground, self.zmp, self.polygon, self.path, self.via_path]

    def _add_field(self, robot: Robot) -> None:
        """The field of ``robot``'s league (turf and lines) and the balls (the preview's and the
        simulated one's)."""
        scene = self.client.scene
        self.field = field_of(robot)
        f = self.field
        centre = field_centre(f)
        self.turf = scene.add_box(
            "/field/turf",
            color=TURF_COLOR,
            dimensions=(f.length + 2 * f.border, f.width + 2 * f.border, 0.01),
            position=(float(centre[0]), float(centre[1]), -0.0051),
        )
        self.field_lines = scene.add_line_segments(
            "/field/lines",
            field_lines(f),
            colors=LINE_COLOR,
            thickness=f.line,
            thickness_units="world",
        )
        self.ball = scene.add_icosphere("/ball", radius=robot.ball.diameter_m / 2, color=BALL_COLOR)
        self._nodes += [self.turf, self.field_lines, self.ball]
        self.sim_ball_radius = robot.ball.radius_m
        self.sim_ball = scene.add_icosphere(
            "/sim/ball", radius=self.sim_ball_radius, color=BALL_COLOR, visible=False
        )
        self._nodes.append(self.sim_ball)

    def size_sim_ball(self, radius: float) -> None:
        """Draw the simulated ball with ``radius`` (m): the ball the simulation played with
        (another record than the robot's own when one was chosen)."""
        old = self.sim_ball
        if old is None or radius == self.sim_ball_radius:
            return
        self.sim_ball_radius = radius
        self.sim_ball = self.client.scene.add_icosphere(
            "/sim/ball", radius=radius, color=BALL_COLOR, visible=False
        )
        self._nodes = [self.sim_ball if n is old else n for n in self._nodes]

    def _add_ghosts(self, size: float) -> None:
        """The onion skin's and the compared kick's ghosts and markers (hidden until asked)."""
        scene = self.client.scene
        self.links = link_pairs(self.model)
        self.ghosts = {
            name: scene.add_line_segments(
                f"/ghost/{name}",
                np.zeros((max(len(self.links), 1), 2, 3)),
                colors=GHOST_COLORS[name],
                thickness=8.0,
                thickness_units="screen",
                visible=False,
            )
            for name in GHOSTS
        }
        self.compare_com = scene.add_icosphere(
            "/compare/com", radius=0.012 * size / 0.22, color=COMPARE_COLOR, visible=False
        )
        self.compare_zmp = scene.add_icosphere(
            "/compare/zmp", radius=0.008 * size / 0.22, color=COMPARE_COLOR, visible=False
        )
        self._nodes += [*self.ghosts.values(), self.compare_com, self.compare_zmp]

    def _add_gizmos(self, size: float) -> None:
        """One transform gizmo per body a kick element poses."""
        scene = self.client.scene
        for body in BODIES:
            g = scene.add_transform_controls(
                f"/gizmo/{body}",
                scale=0.6 * size,
                line_width=2.0,
                depth_test=False,
            )
            g.on_update(self._drag_callback(body, partial(self._gizmo_moved, body)))
            self._gizmos[body] = g
            self._nodes.append(g)
        self.vias = ViaHandles(
            scene,
            size,
            COLORS,
            lambda k: self._drag_callback(via_key(k), partial(self._via_moved, k)),
            self._via_clicked,
        )
        self._nodes += self.vias.nodes

    def _gizmo_moved(self, body: str, phase: str, pose: tuple[float, ...]) -> None:
        self.on_gizmo(body, phase, pose)

    def _via_moved(self, k: int, phase: str, pose: tuple[float, ...]) -> None:
        if self.on_via is not None:
            self.on_via(k, phase, pose)

    def _via_clicked(self, k: int) -> None:
        if self.on_via is not None:
            self.on_via(k, "click", None)

    def _set_geom_groups(self) -> None:
        """Meshes, or the primitive geoms when asked for or when there are no meshes. mjviser
        moves only visible nodes, so the ones shown are re-posed from its last body poses."""
        assert self.mj is not None
        primitives = self.collision_shown or not self.has_meshes
        show_geom_groups(
            self.mj, {PRIMITIVE_GROUP: primitives, MESH_GROUP: self.has_meshes and not primitives}
        )

    def show_collision(self, shown: bool) -> None:
        """Draw the model's primitive geoms (its collision shapes and simple visuals) instead of
        its meshes (``shown``), or the meshes again. A robot without meshes always shows its
        primitives."""
        self.collision_shown = bool(shown)
        with self.client.atomic():
            self._set_geom_groups()

    def set_lighting(self, full: bool) -> None:
        """Full lighting (``full``): viser's default lights casting shadows and its city
        environment map (image-based light and reflections). Plain: the same lights, without
        shadows or environment map (darker colours), which a browser drawing WebGL in software
        (no GPU) draws 15-20 times as fast (2 → 45 frames a second here)."""
        self.full_lighting = bool(full)
        scene = self.client.scene
        with self.client.atomic():
            scene.configure_default_lights(enabled=True, cast_shadow=self.full_lighting)
            scene.configure_environment_map("city" if self.full_lighting else None)

    def _drag_callback(
        self, key: str, moved: Callable[[str, tuple[float, ...]], None]
    ) -> Callable[[Any], None]:
        """A transform control's callback: the pose it is dragged to (from the pose placed at
        the drag's start, in the frame shown, snapped when asked) handed to ``moved(phase,
        pose)``; ``key`` names the drag (a body, or :func:`via_key`)."""

        def cb(event: Any) -> None:
            if event.client is None:
                return  # moved by the server, not dragged
            phase = str(event.phase)
            position = np.asarray(event.target.position, dtype=float)
            wxyz = np.asarray(event.target.wxyz, dtype=float)
            start = self._drags.get(key)
            if phase == "start" or start is None:
                placed = self._placed.get(key) or viser_to_pose(position, wxyz)
                start = DragStart(placed, position, gizmo_rotation(placed, self.gizmo_frame))
                self._drags[key] = start
            pose = dragged_pose(start, position, wxyz, self.snap)
            if phase == "end":
                self._drags.pop(key, None)
            moved(phase, pose)

        return cb

    # ------------------------------------------------------------------ updates

    def qpos_at(self, traj: Trajectory, k: int) -> np.ndarray:
        """MuJoCo qpos of sample ``k``: the torso body's free joint, then the joints."""
        T_site = pose_to_transform(traj.torso[k])
        T_body = T_site @ self._site_to_body
        qpos = np.zeros(self.model.nq)
        qpos[:3] = T_body[:3, 3]
        qpos[3:7] = matrix_to_wxyz(T_body[:3, :3])
        qpos[self._qadr] = traj.q[k]
        return qpos

    def _pose_env(self, qpos: np.ndarray, env: int) -> None:
        """Body poses of robot ``env`` (0 the preview, 1 the simulated one, ``sim_offset`` to
        the preview's right) at a full MuJoCo qpos (nq,)."""
        self.data.qpos[:] = qpos[: self.model.nq]
        mujoco.mj_kinematics(self.model, self.data)
        self._xpos[env] = self.data.xpos + (self.sim_offset if env == 1 else 0.0)
        self._xmat[env] = self.data.xmat.reshape(-1, 3, 3)

    def show_qpos(self, qpos: np.ndarray) -> None:
        """Draw the preview robot at a full MuJoCo qpos (nq,), and the simulated one as last set
        by :meth:`show_sim`: one scene update for both, none when both stand where they were
        last drawn (an edit that leaves the timeline's pose unchanged: mjviser would cast each
        of its ~50 batched poses against viser's type hints and flush to find them unchanged)."""
        assert self.mj is not None
        self._pose_env(qpos, 0)
        if self._sim_hidden:
            self._park_sim()
        drawn = self._drawn
        if drawn is not None and all(map(np.array_equal, drawn, (self._xpos, self._xmat))):
            return
        self._drawn = (self._xpos.copy(), self._xmat.copy())
        self.mj.update_from_arrays(*self._drawn)

    def _park_sim(self) -> None:
        """Hide the simulated robot (far below the ground)."""
        self._xpos[1] = self._xpos[0] - np.array([0.0, 0.0, PARK_DEPTH_M])
        self._xmat[1] = self._xmat[0]

    def show_sample(self, kick: Kick, traj: Trajectory, k: int, support: str | None = None) -> None:
        """Robot, COM, ZMP and support polygon at sample ``k`` (``support``: ``double``,
        ``left`` or ``right``; by default the support of the sample's element)."""
        assert self.robot is not None
        k = int(np.clip(k, 0, len(traj.t) - 1))
        with self.client.atomic():
            self.show_qpos(self.qpos_at(traj, k))
            com = traj.com[k]
            place(self.com, com)
            place(self.com_ground, (com[0], com[1], 0.002))
            place(self.zmp, (traj.zmp[k, 0], traj.zmp[k, 1], 0.003))
            if support is None:
                support = kick.elements[int(traj.element[k])].support
            poly = support_polygon(self.robot, support, traj.left_foot[k], traj.right_foot[k])
            self.polygon.points = closed_loop(poly, POLYGON_SEGMENTS, z=0.001)

    def show_path(self, kick: Kick, traj: Trajectory) -> None:
        """The kick foot's path over the whole kick, resampled to a fixed number of points."""
        poses = traj.pose(f"{kick.kick_foot}_foot")
        ts = np.linspace(traj.t[0], traj.t[-1], PATH_POINTS)
        pts = np.stack([np.interp(ts, traj.t, poses[:, i]) for i in range(3)], axis=1)
        self.path.points = np.stack([pts[:-1], pts[1:]], axis=1)
        color = COLORS[f"{kick.kick_foot}_foot"]
        self.path.colors = np.broadcast_to(np.array(color, dtype=np.uint8), (PATH_POINTS - 1, 2, 3))

    def show_via_path(self, kick: Kick, traj: Trajectory, element: int | None) -> None:
        """The path of the body other than the kick foot that has via poses in ``element`` (the
        torso, or a swing foot that is not the kick foot) over that element, so that its via
        handles sit on a drawn path; hidden when there is none (or for None)."""
        e = kick.elements[element] if element is not None else None
        bodies = sorted({v.body for v in e.via} - {f"{kick.kick_foot}_foot"}) if e else []
        if not bodies or element is None:
            if self.via_path.visible:
                self.via_path.visible = False
            return
        poses = traj.pose(bodies[0])
        ts = np.linspace(traj.boundaries[element], traj.boundaries[element + 1], PATH_POINTS)
        pts = np.stack([np.interp(ts, traj.t, poses[:, i]) for i in range(3)], axis=1)
        self.via_path.points = np.stack([pts[:-1], pts[1:]], axis=1)
        color = np.array(COLORS[bodies[0]], dtype=np.uint8)
        self.via_path.colors = np.broadcast_to(color, (PATH_POINTS - 1, 2, 3))
        if not self.via_path.visible:
            self.via_path.visible = True

    def place_ball(self, kick: Kick, traj: Trajectory) -> None:
        """The ball where the kick meets it (:func:`ball_at_kick`), before any simulation."""
        assert self.robot is not None
        place(self.ball, ball_at_kick(self.robot, kick, traj))

    def frame(self, traj: Trajectory) -> None:
        """Point the tab's camera at the whole robot (standing at the kick's start) and the ball,
        from the front right and above, at a distance that fits the robot in the view."""
        self.data.qpos[:] = self.qpos_at(traj, 0)
        mujoco.mj_kinematics(self.model, self.data)
        height = max(robot_height(self.model, self.data), 0.1)
        fov = float(self.client.camera.fov or np.radians(75.0))
        target = np.array([0.1 * height, 0.0, 0.4 * height])
        self._framing = (target, 1.1 * height / np.tan(fov / 2))
        self.look_from(FRAME_DIRECTION)

    def look_from(self, direction: np.ndarray, at: np.ndarray | None = None) -> None:
        """Point the camera at ``at`` (m; the framing view's look-at point by default) from
        ``direction`` (unit, look-at point → camera) at the framing view's distance."""
        target, distance = self._framing
        target = target if at is None else np.asarray(at, dtype=float)
        camera = self.client.camera
        with self.client.atomic():
            camera.position = target + distance * np.asarray(direction, dtype=float)
            camera.look_at = target
        self._follow = None  # a follow goes on from this view

    def preset(self, preset: Preset, kick_foot: str) -> None:
        """Look from ``preset`` (:data:`server.editor.camera.PRESETS`) at the framing view's
        look-at point (*follow kick foot* starts there; :meth:`follow_foot` moves it)."""
        self.look_from(preset_direction(preset, kick_foot))

    def follow_foot(self, kick: Kick, traj: Trajectory, k: int) -> None:
        """Look at the kick foot at sample ``k`` from the framing view's direction and distance
        (its height the framing view's look-at height)."""
        foot = traj.pose(f"{kick.kick_foot}_foot")[int(np.clip(k, 0, len(traj.t) - 1)), :3]
        target = np.array([foot[0], foot[1], self._framing[0][2]])
        self.look_from(FRAME_DIRECTION, at=target)

    def follow(self, point: np.ndarray) -> None:
        """Point the tab's camera at ``point`` (m, stance frame) horizontally, keeping the view
        the user has now relative to its look-at point (their zoom and orbit, read from the
        camera each call: position and look-at come as one pair, from the browser's last
        report or from the last move sent, so a report that lags the moves sent still gives
        the same offset). The look-at point moves over ``point`` at the height it had when
        following began; the view before that is kept for :meth:`restore_view`
        (:meth:`unfollow` forgets it)."""
        camera = self.client.camera
        position = np.asarray(camera.position, dtype=float).copy()
        look_at = np.asarray(camera.look_at, dtype=float).copy()
        if self._follow is None:
            self._follow = (position, look_at)
        height = float(self._follow[1][2])
        offset = position - look_at
        p = np.asarray(point, dtype=float)
        target = np.array([p[0], p[1], height])
        with self.client.atomic():
            # viser moves the look-at point with the position: the position first, then the
            # look-at point, or the camera looks past the ball by the position's move
            camera.position = target + offset
            camera.look_at = target

    def unfollow(self) -> None:
        """Stop following, the camera left where it is: the next :meth:`follow` begins again
        from the camera's view then."""
        self._follow = None

    def restore_view(self) -> None:
        """Stop following and put the camera back to the view it had when following began."""
        if self._follow is not None:
            position, look_at = self._follow
            self._follow = None
            camera = self.client.camera
            with self.client.atomic():
                camera.position = position
                camera.look_at = look_at

    def place_gizmos(self, kick: Kick, element: int) -> None:
        """Put the gizmos on the element's target poses, oriented in the frame chosen
        (:attr:`gizmo_frame`), and show those chosen (:attr:`gizmos_for`); a gizmo being dragged
        stays in the user's hand."""
        e = kick.elements[element]
        shown = gizmo_bodies(self.gizmos_for, e.support, kick.kick_foot)
        for body in BODIES:
            pose = e.pose(body).as_tuple()
            self._placed[body] = pose
            g = self._gizmos[body]
            if body not in self._drags:
                place(g, pose[:3], matrix_to_wxyz(gizmo_rotation(pose, self.gizmo_frame)))
            if g.visible != (body in shown):
                g.visible = body in shown
        self.place_vias(e)

    def place_vias(self, element: Element | None) -> None:
        """Put the via handles on ``element``'s via poses (hide them for None)."""
        dragged = {k for k in range(MAX_VIA) if via_key(k) in self._drags}
        placed = self.vias.place(element, self.gizmo_frame, self.via_selected, dragged)
        for k in range(MAX_VIA):
            self._placed.pop(via_key(k), None)
        self._placed.update({via_key(k): pose for k, pose in placed.items()})

    @property
    def dragging(self) -> bool:
        """True while a gizmo is being dragged."""
        return bool(self._drags)

    def drop_drags(self) -> None:
        """Forget the drags under way (a refused drag: the gizmo goes back to its pose)."""
        self._drags.clear()

    def hide_gizmos(self) -> None:
        """Hide the gizmos (a kick without element poses: a walk-kick's step sequence)."""
        for g in self._gizmos.values():
            if g.visible:
                g.visible = False
        self.place_vias(None)

    def gizmo(self, body: str) -> Any:
        return self._gizmos[body]

    def show_ghost(self, name: str, qpos: np.ndarray | None) -> None:
        """Draw ghost ``name`` (:data:`GHOSTS`) at a full MuJoCo qpos (nq,), or hide it."""
        g = self.ghosts[name]
        if qpos is None:
            if g.visible:
                g.visible = False
            return
        self.data.qpos[:] = qpos[: self.model.nq]
        mujoco.mj_kinematics(self.model, self.data)
        points = self.data.xpos[self.links].astype(np.float32)
        if len(self.links) and not np.array_equal(points, g.points):  # sent only when moved
            g.points = points
        if not g.visible:
            g.visible = True

    def show_compare_markers(self, com: np.ndarray | None, zmp: np.ndarray | None) -> None:
        """The compared kick's COM (m, 3) and ZMP (m, 2) in its colour, or hidden."""
        for marker, p in ((self.compare_com, com), (self.compare_zmp, zmp)):
            if p is None:
                if marker.visible:
                    marker.visible = False
                continue
            xyz = np.asarray(p, dtype=float)
            where = np.array([xyz[0], xyz[1], xyz[2] if len(xyz) > 2 else 0.004])
            if not np.array_equal(where, marker.position):  # sent only when moved
                marker.position = where
            if not marker.visible:
                marker.visible = True

    def show_sim(self, qpos: np.ndarray | None, ball: np.ndarray | None) -> None:
        """Set the simulated state (robot qpos, ball centre m) shown beside the preview; ``None``
        hides the simulated robot or ball. The robot is drawn by the next :meth:`show_sample`."""
        if self.sim_ball is not None:
            self.sim_ball.visible = ball is not None
            if ball is not None:
                self.sim_ball.position = np.asarray(ball, dtype=float) + self.sim_offset
        self._sim_hidden = qpos is None
        if qpos is not None:
            self._pose_env(qpos, 1)


def place(handle: Any, position: ArrayLike | None = None, wxyz: ArrayLike | None = None) -> None:
    """Set a scene node's ``position`` (m) and ``wxyz`` (quaternion) where they differ from what
    it holds: viser casts each assigned pose before it finds it unchanged, at several times the
    cost of this comparison."""
    for name, value in (("position", position), ("wxyz", wxyz)):
        if value is not None and not np.array_equal(getattr(handle, name), value):
            setattr(handle, name, value)


def closed_loop(poly: np.ndarray, segments: int, z: float) -> np.ndarray:
    """Line segments (segments, 2, 3) around a polygon (k, 2), padded with zero-length ones."""
    k = len(poly)
    pts = np.column_stack([poly, np.full(k, z)])
    seg = np.stack([pts, np.roll(pts, -1, axis=0)], axis=1)
    if k >= segments:
        return seg[:segments]
    pad = np.repeat(seg[-1:, 1:2].repeat(2, axis=1), segments - k, axis=0)
    return np.concatenate([seg, pad])
