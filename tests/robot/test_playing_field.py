"""Ball and surface records: the shipped ones load with their sources, a bad one is refused by
name, and the contact figures derived from them follow from the physics they state."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import pytest

from designer.errors import FieldError, PlatformError
from designer.robot.platform import load_robot
from designer.robot.playing_field import (
    SHIPPED_DIR,
    _exit,
    contact_solref,
    load_balls,
    load_surfaces,
    rolling_torque_nm,
)


def test_every_shipped_record_has_sources_and_ordered_ranges() -> None:
    balls, surfaces = load_balls(SHIPPED_DIR), load_surfaces(SHIPPED_DIR)
    assert {"hl_kidsize_tennis", "spl_street_hockey", "hl_kidsize_fifa1"} <= set(balls)
    assert {"hl_carpet", "spl_turf", "hl_turf"} <= set(surfaces)
    for ball in balls.values():
        assert ball.sources and ball.restitution.low <= ball.restitution.nominal
    # the figures the issue names, held against their sources
    tennis = balls["hl_kidsize_tennis"]
    assert tennis.restitution.low == pytest.approx(math.sqrt(135 / 254), abs=1e-3)  # ITF
    assert tennis.restitution.high == pytest.approx(math.sqrt(147 / 254), abs=1e-3)
    assert tennis.construction == "shell"
    assert surfaces["spl_turf"].rolling_deceleration_mps2.nominal == 0.35  # B-Human


def test_each_platform_plays_its_leagues_ball() -> None:
    assert load_robot("darwin_op").ball.id == "hl_kidsize_tennis"
    assert load_robot("darwin_op").surface.id == "hl_carpet"
    assert load_robot("nao").ball.id == "spl_street_hockey"
    assert load_robot("op3").ball.id == "hl_kidsize_fifa1"
    assert load_robot("nimbro_op2x").ball.id == "hl_adultsize_fifa5"


def test_a_bad_record_is_refused_naming_file_record_and_field(tmp_path: Path) -> None:
    text = (SHIPPED_DIR / "balls.toml").read_text()
    (tmp_path / "balls.toml").write_text(
        text.replace("nominal = 0.745, low = 0.729", "nominal = 0.7, low = 0.729")
    )
    with pytest.raises(PlatformError, match=r"balls.toml: hl_kidsize_tennis.restitution"):
        load_balls(tmp_path)


def test_an_unknown_ball_is_refused_naming_the_field_and_the_known(tmp_path: Path) -> None:
    robot = load_robot("darwin_op")
    with pytest.raises(FieldError, match=r"ball 'beach': unknown; known are .*hl_kidsize_tennis"):
        robot.field_named(ball="beach")
    shutil.copytree(robot.folder, tmp_path / "darwin_op")
    toml = tmp_path / "darwin_op" / "platform.toml"
    toml.write_text(toml.read_text().replace('"hl_kidsize_tennis"', '"beach"'))
    with pytest.raises(PlatformError, match=r"darwin_op/platform.toml: ball.name: ball 'beach'"):
        load_robot("darwin_op", tmp_path)


def test_a_robot_on_another_field_is_one_object_per_choice() -> None:
    robot = load_robot("darwin_op")
    assert robot.on_field() is robot
    other = robot.field_named(ball="spl_street_hockey", surface="spl_turf")
    assert other.ball.id == "spl_street_hockey" and other.spec is robot.spec
    assert robot.field_named(ball="spl_street_hockey", surface="spl_turf") is other
    assert other.key != robot.key


@pytest.mark.parametrize("e", [0.3, 0.45, 0.745, 0.908])
def test_contact_solref_gives_the_restitution_of_a_contact_that_only_pushes(e: float) -> None:
    timeconst, dampratio = contact_solref(e, 0.005, 0.95)
    zeta = dampratio * math.sqrt(0.95)
    assert _exit(zeta)[1] == pytest.approx(e, abs=1e-6)
    # MuJoCo's stiffness d·k = (d / (d·tc·dr)²) sets the contact's length: 5 ms
    omega = math.sqrt(0.95) / (0.95 * timeconst * dampratio)
    assert _exit(zeta)[0] / omega == pytest.approx(0.005, rel=1e-6)
    # a contact that may pull (no clamp) would bounce less: exp(-ζπ/√(1-ζ²)) < e
    assert math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)) < e


def test_rolling_torque_gives_the_surfaces_deceleration() -> None:
    balls, surfaces = load_balls(SHIPPED_DIR), load_surfaces(SHIPPED_DIR)
    ball, surface = balls["hl_kidsize_tennis"], surfaces["hl_carpet"]
    torque = rolling_torque_nm(ball, surface)
    # about the contact point the shell's inertia is m r² (1 + 2/3): a = M r / I_c
    inertia = ball.mass_kg * ball.radius_m**2 * (5 / 3)
    assert torque * ball.radius_m / inertia == pytest.approx(0.35)
