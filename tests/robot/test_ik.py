import numpy as np
import pinocchio as pin
import pytest

from designer.frames import pose_to_transform
from designer.robot.ik import AnalyticLegIK, NumericLegIK, solver_for
from designer.robot.platform import Robot, load_robot


def random_reachable(robot: Robot, n: int, seed: int = 3):
    """Joint angles within limits (coupled joints equal) and the sole/torso poses they give."""
    rng = np.random.default_rng(seed)
    q = np.repeat(robot.q_stance[None], n, axis=0)
    for side in ("left", "right"):
        idx = robot.leg_index[side]
        lo, hi = robot.lower[idx], robot.upper[idx]
        mid, half = (lo + hi) / 2, (hi - lo) / 2
        q[:, idx] = mid + 0.6 * half * rng.uniform(-1, 1, size=(n, 6))
        q[:, idx[3]] = rng.uniform(max(lo[3], 0.2), min(hi[3], 1.8), n)  # bent knee: one solution
    for a, b in robot.spec.legs.coupled:
        q[:, robot.joint_names.index(b)] = q[:, robot.joint_names.index(a)]
    m, d = robot.pin_model, robot.pin_model.createData()
    base = np.zeros((n, 7))
    base[:, 6] = 1.0
    Q = robot.pin_configuration(base, q)
    frames = {
        s: m.getFrameId(s, pin.FrameType.OP_FRAME) for s in ("torso", "left_sole", "right_sole")
    }
    T = {s: np.zeros((n, 4, 4)) for s in frames}
    for i in range(n):
        pin.framesForwardKinematics(m, d, Q[i])
        for s, f in frames.items():
            T[s][i] = d.oMf[f].homogeneous
    return q, T


def _fk(robot, q):
    m, d = robot.pin_model, robot.pin_model.createData()
    base = np.zeros((len(q), 7))
    base[:, 6] = 1.0
    Q = robot.pin_configuration(base, q)
    out = {s: np.zeros((len(q), 4, 4)) for s in ("left_sole", "right_sole")}
    for i in range(len(q)):
        pin.framesForwardKinematics(m, d, Q[i])
        for s in out:
            out[s][i] = d.oMf[m.getFrameId(s, pin.FrameType.OP_FRAME)].homogeneous
    return out


def test_round_trip_ik_fk_on_every_platform(robot):
    q_true, T = random_reachable(robot, 40)
    sol = solver_for(robot).solve(T["torso"], {"left": T["left_sole"], "right": T["right_sole"]})
    q = q_true.copy()
    for side, s in sol.items():
        assert s.reachable.all(), side
        q[:, robot.leg_index[side]] = s.q
    back = _fk(robot, q)
    for site in ("left_sole", "right_sole"):
        assert np.abs(back[site][:, :3, 3] - T[site][:, :3, 3]).max() < 1e-6
        dR = np.einsum("nji,njk->nik", back[site][:, :3, :3], T[site][:, :3, :3])
        angle = np.arccos(np.clip((np.trace(dR, axis1=1, axis2=2) - 1) / 2, -1, 1))
        assert angle.max() < 1e-5


def test_no_pose_of_the_legs_is_beyond_the_chains_reach(robot):
    """The numeric solver's beyond-reach test is sound on every platform: sole poses the joints
    reach (over their whole ranges, straight knees included) are never flagged; a sole pushed
    farther than the chain's largest reach is."""
    rng = np.random.default_rng(7)
    n = 400
    q = np.repeat(robot.q_stance[None], n, axis=0)
    for side in ("left", "right"):
        idx = robot.leg_index[side]
        q[:, idx] = rng.uniform(robot.lower[idx], robot.upper[idx], size=(n, 6))
        q[: n // 4, idx[3]] = np.clip(0.0, robot.lower[idx[3]], robot.upper[idx[3]])
    for a, b in robot.spec.legs.coupled:
        q[:, robot.joint_names.index(b)] = q[:, robot.joint_names.index(a)]
    _, T = random_reachable(robot, 1)
    torso = np.linalg.inv(T["torso"][0])
    soles = _fk(robot, q)
    ik = NumericLegIK(robot)
    rel = {side: torso @ soles[f"{side}_sole"] for side in ("left", "right")}
    for side, beyond in ik.beyond_reach(rel).items():
        assert not beyond.any(), side
    first, _, reach = ik.chain_reach["left"]
    far = rel["left"][:1].copy()
    away = far[0, :3, 3] - first
    far[0, :3, 3] = first + away / np.linalg.norm(away) * (reach + 0.2)  # the sole 0.2 m beyond
    assert ik.beyond_reach({"left": far})["left"].all()


def test_a_target_beyond_reach_is_solved_without_the_seeds(monkeypatch):
    """A leg whose target no pose reaches is solved from its warm start alone (the seeds can
    only move its nearest pose by 1e-7 of its error), and still reported unreachable."""
    nimbro = load_robot("nimbro_op2x")
    _, T = random_reachable(nimbro, 1)
    ik = NumericLegIK(nimbro)
    calls: list[int] = []
    lm = ik._lm

    def counted(*args: object) -> object:
        calls.append(1)
        return lm(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(ik, "_lm", counted)
    down = T["left_sole"].copy()
    down[0, 2, 3] -= 0.3  # 30 cm below a reachable pose: beyond the leg
    sol = ik.solve(T["torso"], {"left": down, "right": T["right_sole"]})
    assert not sol["left"].reachable[0] and sol["right"].reachable[0]
    assert len(calls) == 2  # one solve a leg: no seed for the left one, none needed on the right


def test_analytic_and_numeric_agree(darwin):
    q_true, T = random_reachable(darwin, 10)
    soles = {"left": T["left_sole"], "right": T["right_sole"]}
    a = AnalyticLegIK(darwin).solve(T["torso"], soles)
    n = NumericLegIK(darwin).solve(T["torso"], soles)
    for side in ("left", "right"):
        np.testing.assert_allclose(a[side].q, q_true[:, darwin.leg_index[side]], atol=1e-9)
        np.testing.assert_allclose(n[side].q, a[side].q, atol=1e-6)


def test_numeric_ik_remembers_solutions_and_is_thread_safe():
    import threading

    from designer.robot.platform import load_robot

    robot = load_robot("nao")
    _, T = random_reachable(robot, 12, seed=11)
    soles = {"left": T["left_sole"], "right": T["right_sole"]}
    ik = NumericLegIK(robot)
    first = ik.solve(T["torso"], soles)
    calls = []
    original = ik._solve_group

    def counting(*a):
        calls.append(1)
        return original(*a)

    ik._solve_group = counting  # type: ignore[method-assign]
    again = ik.solve(T["torso"], soles)
    assert calls == []  # every target remembered
    for side in ("left", "right"):
        np.testing.assert_array_equal(again[side].q, first[side].q)
    # concurrent solves of other targets give what a lone solve gives
    _, T2 = random_reachable(robot, 12, seed=12)
    soles2 = {"left": T2["left_sole"], "right": T2["right_sole"]}
    alone = NumericLegIK(robot).solve(T2["torso"], soles2)
    fresh = NumericLegIK(robot)
    results: list[dict] = []
    threads = [
        threading.Thread(target=lambda: results.append(fresh.solve(T2["torso"], soles2)))
        for _ in range(3)
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for res in results:
        for side in ("left", "right"):
            np.testing.assert_allclose(res[side].q, alone[side].q, atol=1e-9)


@pytest.mark.parametrize("support", ["left", "right"])
def test_shared_hip_joint_leaves_the_support_foot_exact(support):
    """NAO's HipYawPitch cannot meet a lifted, pitched foot under a shifted torso exactly: what it
    cannot meet goes to the foot in the air, the sole on the ground is met."""
    from designer.robot.platform import load_robot

    nao = load_robot("nao")
    sign = 1.0 if support == "left" else -1.0
    y = nao.spec.stance.left_foot.y
    torso = pose_to_transform(np.array([[-0.0055, sign * 0.05, 0.295, 0.0, 0.0, 0.0]]))
    ground = pose_to_transform(np.array([[0.0, sign * y, 0.0, 0.0, 0.0, 0.0]]))
    air = pose_to_transform(np.array([[-0.07, -sign * y, 0.06, 0.0, np.radians(30), 0.0]]))
    swing = "right" if support == "left" else "left"
    sol = NumericLegIK(nao).solve(torso, {support: ground, swing: air})
    ground_m, ground_rad = sol[support].error_m, sol[support].error_rad
    air_rad = sol[swing].error_rad
    assert ground_m is not None and ground_rad is not None and air_rad is not None
    assert ground_m[0] < 1e-6 and ground_rad[0] < 1e-4
    assert sol[support].reachable[0]
    assert air_rad[0] > 1e-3  # the leftover
