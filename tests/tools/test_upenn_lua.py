"""The Lua sandbox of the authors' configuration files (designer.tools.upenn_lua): the fixtures'
tables read as the authors' figures, and bad Lua refused by file, line and rule within a bound of
time and memory, with nothing of the machine reachable."""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest

pytest.importorskip("lupa")

from designer.errors import KickDesignerError
from designer.tools.upenn_lua import (
    MAX_INSTRUCTIONS,
    MAX_SOURCE_BYTES,
    MAX_VALUES,
    LuaConfigError,
    evaluate_lua,
    read_lua,
)

FIXTURES = Path(__file__).parent / "upenn"


def test_the_kick_fixture_reads_as_nested_tables_in_radians() -> None:
    config = read_lua(FIXTURES / "Config_Test_Kick.lua")
    kick = config["kick"]
    assert sorted(kick["def"]) == [
        "kickForwardLeft",
        "kickForwardRight",
        "kickSideLeft",
        "kickSideRight",
    ]
    row = kick["def"]["kickForwardRight"]["def"][2]
    assert row[:2] == [3, 0.1] and row[3] == [-0.06, 0.0, 0]
    assert row[5] == pytest.approx(math.radians(40.0))
    # vector.new scaled on either side: element-wise radians
    assert kick["qLArm"] == pytest.approx([math.radians(a) for a in (95, 22, -135)])
    assert kick["qRArm"] == pytest.approx([math.radians(a) for a in (95, -22, -135)])
    assert config["gyroFactor"] == pytest.approx(0.273 * math.pi / 300 / 1024)


def test_the_walk_fixture_sees_config_servo_and_its_later_definition() -> None:
    walk = read_lua(FIXTURES / "Config_Test_Walk.lua")["walk"]
    assert walk["ankleImuParamX"][0] == 0.5  # the Config.servo.pid == 1 branch
    side = walk["walkKickDef"]["SideLeft"]  # the second definition replaced the first
    assert side[0][6][2] == pytest.approx(math.radians(10.0))
    assert walk["walkKickDef"]["FrontLeft"][2][0] == walk["tStep"] == 0.25
    assert (
        read_lua(FIXTURES / "Config_Test_Walk.lua", servo_pid=0)["walk"]["ankleImuParamX"][0] == 0.9
    )


@pytest.mark.parametrize(
    ("source", "line", "rule"),
    [
        ("x = 1\ny = = 2", 2, "unexpected symbol"),
        ("os.execute('touch /tmp/pwned')", 1, "'os' is not in the sandbox"),
        ("local f = io.open('/etc/passwd')", 1, "'io' is not in the sandbox"),
        ("x = 1\n\ndofile('/etc/passwd')", 3, "'dofile' is not in the sandbox"),
        ("f = load('return 1')", 1, "'load' is not in the sandbox"),
        ("f = loadstring('return 1')", 1, "'loadstring' is not in the sandbox"),
        ("x = debug.getinfo(1)", 1, "'debug' is not in the sandbox"),
        ("require('Body')", 1, "require 'Body': no module is loaded from disk"),
        ("x = Config.walk.bodyHeight", 1, "Config.walk is not provided by the importer's stub"),
        ("x = ('abc'):find('b')", 1, "'find' is not in the sandbox"),
        ("ok = pcall(error)", 1, "'pcall' is not in the sandbox"),
        ("x = 1\nwhile true do end", 2, "runs too long"),
    ],
)
def test_bad_lua_is_refused_by_file_line_and_rule(source: str, line: int, rule: str) -> None:
    with pytest.raises(LuaConfigError) as info:
        evaluate_lua(source, "dir/bad.lua")
    err = info.value
    assert isinstance(err, KickDesignerError)
    assert err.line == line and rule in err.rule
    assert str(err).startswith(f"dir/bad.lua:{line}: ")


def test_an_endless_loop_stops_within_the_instruction_bound() -> None:
    start = time.process_time()
    with pytest.raises(LuaConfigError, match=f"over {MAX_INSTRUCTIONS} Lua instructions"):
        evaluate_lua("local n = 0\nrepeat n = n + 1 until false", "loop.lua")
    assert time.process_time() - start < 30.0  # bounded (the bound itself is 2 s of CPU)


@pytest.mark.parametrize(
    "source",
    [
        "local t = {} for i = 1, 1e9 do t[i] = i end",
        "s = string.rep('x', 1e9)",
        "function f() return f() + 1 end f()",
    ],
)
def test_memory_hungry_lua_is_refused_by_the_memory_bound(source: str) -> None:
    with pytest.raises(LuaConfigError, match=r"MiB of Lua memory|stack overflow"):
        evaluate_lua(source, "huge.lua")


def test_tables_beyond_the_value_bound_are_refused() -> None:
    with pytest.raises(LuaConfigError, match=f"over {MAX_VALUES} values"):
        evaluate_lua(f"t = {{}} for i = 1, {MAX_VALUES + 10} do t[i] = i end", "big.lua")


def test_a_file_beyond_the_size_bound_is_refused_unread(tmp_path: Path) -> None:
    path = tmp_path / "large.lua"
    path.write_text("-- " + "x" * MAX_SOURCE_BYTES)
    with pytest.raises(LuaConfigError, match=f"a configuration file may have {MAX_SOURCE_BYTES}"):
        read_lua(path)


def test_nothing_of_python_or_the_machine_is_reachable(tmp_path: Path) -> None:
    marker = tmp_path / "pwned"
    values = evaluate_lua(
        "a = python\nb = _G\nc = package.loaded\nd = package.loadlib\ne = string.dump\n"
        "f = collectgarbage\ng = coroutine\nh = require\n",
        "probe.lua",
    )
    assert {k: values.get(k) for k in "abcdefg"} == dict.fromkeys("abcdefg")
    with pytest.raises(LuaConfigError):
        evaluate_lua(f"os.execute('touch {marker}')", "x.lua")
    assert not marker.exists()
