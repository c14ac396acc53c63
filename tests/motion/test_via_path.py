"""The path through via poses: through each via pose at its time, velocity and acceleration
continuous at the via times and the element boundaries, the smooth profile unchanged by a via
pose placed on its own path."""

from __future__ import annotations

import numpy as np
import pytest

from designer.kick.io import BODIES
from designer.kick.model import POSE_FIELDS
from designer.motion.interpolate import interpolate
from designer.motion.trajectory import generate, stance_of
from tests.kick.via_helpers import with_via
from tests.motion.test_interpolate import on_grid, swing_variant

RATE = 2000


def jumps(poses, t_at, rate=RATE):
    """(velocity change, acceleration change) per sample across time ``t_at`` (s, on the sample
    grid) over their largest change a few samples either side: a continuous quantity changes by
    about as much across ``t_at`` as beside it (ratio ≈ 1), a jump by far more."""
    v = np.diff(poses, axis=0) * rate
    a = np.diff(v, axis=0) * rate
    out = []
    for x in (v, a):
        dx = np.abs(np.diff(x, axis=0))
        s = round(t_at * rate) - (1 if x is v else 2)
        near = np.concatenate([dx[s - 6 : s - 2], dx[s + 3 : s + 7]]).max(axis=0)
        out.append(float((dx[s - 1 : s + 2].max(axis=0) / (near + 1e-3)).max()))
    return out


@pytest.fixture
def swing_kick(front_right):
    """darwin_op's front kick with a Cartesian swing (element 3) and durations on the grid."""
    return on_grid(swing_variant(front_right))


def test_path_passes_each_via_pose_at_its_time(darwin, swing_kick):
    kick = with_via(swing_kick, 4, "right_foot", 0.4, z=0.03, x=-0.02, pitch=10.0)
    path = interpolate(kick, stance_of(darwin), RATE)
    via = kick.elements[4].via[0]
    s = round((path.boundaries[4] + via.t * kick.elements[4].duration) * RATE)
    want = np.array(via.pose.as_tuple())
    want[3:] = np.radians(want[3:])
    np.testing.assert_allclose(path.poses[s, BODIES.index("right_foot")], want, atol=1e-9)


def test_velocity_and_acceleration_continuous_at_via_and_boundaries(darwin, swing_kick):
    # element 4 follows the swing (it starts at the swing's end speed); element 1 from rest
    kick = with_via(swing_kick, 4, "right_foot", 0.4, z=0.03, x=-0.02, pitch=10.0)
    kick = with_via(kick, 1, "right_foot", 0.5, z=0.02)
    kick = with_via(kick, 1, "torso", 0.3, y=0.005)
    path = interpolate(kick, stance_of(darwin), RATE)
    times = [*path.boundaries[1:6], path.boundaries[4] + 0.4 * kick.elements[4].duration]
    times += [path.boundaries[1] + f * kick.elements[1].duration for f in (0.3, 0.5)]
    for t_at in times:
        for body in ("right_foot", "torso"):
            dv, da = jumps(path.poses[:, BODIES.index(body)], float(t_at))
            assert dv < 3 and da < 3, (t_at, body, dv, da)
    # the same measure sees the jumps of a linear element (velocity) at its ends
    linear = kick.elements[5].model_copy(update={"profile": "linear"})
    stepped = kick.model_copy(update={"elements": [*kick.elements[:5], linear, *kick.elements[6:]]})
    jumped = interpolate(stepped, stance_of(darwin), RATE)
    dv, _ = jumps(jumped.poses[:, BODIES.index("right_foot")], float(jumped.boundaries[5]))
    assert dv > 20


def test_a_via_pose_on_the_smooth_path_leaves_it_unchanged(darwin, swing_kick):
    before = interpolate(swing_kick, stance_of(darwin), RATE)
    e, f = 1, 0.35  # smooth, from rest to rest
    s = round((before.boundaries[e] + f * swing_kick.elements[e].duration) * RATE)
    here = before.poses[s, BODIES.index("right_foot")].copy()
    target = np.array(swing_kick.elements[e].right_foot.as_tuple())
    delta = here - np.concatenate([target[:3], np.radians(target[3:])])
    delta[3:] = np.degrees(delta[3:])
    change = {n: float(d) for n, d in zip(POSE_FIELDS, delta, strict=True)}
    kick = with_via(swing_kick, e, "right_foot", f, **change)
    after = interpolate(kick, stance_of(darwin), RATE)
    np.testing.assert_allclose(after.poses, before.poses, atol=1e-9)


def test_generate_solves_the_via_pose(darwin, swing_kick):
    """The joint trajectory reaches the via pose: the generated (and exported) samples pass it."""
    kick = with_via(swing_kick, 4, "right_foot", 0.4, z=0.03, x=-0.02)
    traj = generate(kick, darwin, rate=RATE)
    plain = generate(swing_kick, darwin, rate=RATE)
    s = round((traj.boundaries[4] + 0.4 * kick.elements[4].duration) * RATE)
    assert traj.legs["right"].reachable[s]
    np.testing.assert_allclose(traj.right_foot[s, :3], kick.elements[4].via[0].pose.as_tuple()[:3])
    assert not np.allclose(traj.q[s], plain.q[s])
