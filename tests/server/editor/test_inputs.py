"""Every GUI input's rules hold on the server (issue 19, item 8): a websocket client that sends
a value the page would not let a user enter (Trials = 21 or −5, 2.5 trials, ``"high"`` for a
number, an unknown option, a new ``max``) is refused with the rule named, and nothing runs."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import msgspec
import pytest
import viser

from designer.kick.io import SAVED_DIGITS
from server.app import Designer
from server.editor.inputs import number_input, rule_broken
from server.viser_adapter import handle_id

from ...conftest import wait_for
from ..guard.test_viser_security import CAMERA, _start, gui_text, own_origin, ws


@pytest.fixture(scope="module")
def designer(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Designer]:
    d = _start(tmp_path_factory.mktemp("inputs"))
    yield d
    d.stop()


def _update(conn: Any, handle: Any, updates: dict[str, Any]) -> None:
    message = {"type": "GuiUpdateMessage", "uuid": handle_id(handle), "updates": updates}
    conn.send(msgspec.msgpack.encode(message))


def _refused(tab: Any, conn: Any, handle: Any, updates: dict[str, Any], message: str) -> None:
    """Send ``updates`` for ``handle``; wait until they are refused, saying ``message``."""
    seen = tab.rules.count
    _update(conn, handle, updates)
    wait_for(lambda: tab.rules.count > seen, f"{updates} refused")
    wait_for(lambda: message in tab.last_message, message, state=lambda: tab.last_message)


def test_values_outside_an_inputs_rules_are_refused_on_the_server(designer: Designer) -> None:
    before = set(designer.context.tabs)
    with ws(designer, own_origin(designer)) as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        assert gui_text(conn, "front_right")
        new = wait_for(lambda: set(designer.context.tabs) - before, "the tab")
        tab = designer.context.tabs[next(iter(new))]
        trials = tab.simulate.h.trials
        z = tab.element.h.fields["right_foot.z"]
        z_before = tab.session.kick.elements[0].right_foot.z
        cases: list[tuple[Any, dict[str, Any], str]] = [
            (trials, {"value": 21}, "Trials: 21 is above the maximum, 20; refused"),
            (trials, {"value": -5}, "Trials: -5 is below the minimum, 1; refused"),
            (trials, {"value": 2.5}, "Trials: 2.5 is not a whole number of steps of 1 from 1"),
            (trials, {"max": 1000}, "Trials: the page may set only the value, not max"),
            (z, {"value": "high"}, "elements[0].right_foot.z: 'high' is not a number; refused"),
            (
                tab.simulate.h.video_size,
                {"value": "4000 × 4000"},
                "Video size: '4000 × 4000' is not one of",
            ),
            (tab.simulate.h.progress, {"value": 50.0}, "is not set by the page; refused"),
        ]
        for handle, updates, message in cases:
            _refused(tab, conn, handle, updates, message)
        assert trials.value == 1 and trials.max == 20
        assert tab.session.kick.elements[0].right_foot.z == z_before
        assert not tab.simulate.running()  # nothing was started
        # a value inside the rules goes through as before
        _update(conn, trials, {"value": 3})
        wait_for(lambda: trials.value == 3, "Trials = 3 accepted")


def test_rules_name_the_value_and_the_rule(viser_server: viser.ViserServer) -> None:
    gui = viser_server.gui
    seed = gui.add_number("Seed", initial_value=0, min=0, max=10, step=1)
    assert rule_broken(seed, 7) == ""
    assert rule_broken(seed, True) == "True is not a number"
    assert rule_broken(seed, float("nan")) == "nan is not a number"
    assert rule_broken(gui.add_checkbox("Show", False), "yes") == "'yes' is not true or false"
    assert rule_broken(gui.add_button("Go"), False) == "False is not a button press"
    duration = number_input(gui, "Duration (s)", 0.5, min=0.001, max=10.0, step=0.01)
    assert rule_broken(duration, 0.2198) == ""  # a float field: any value in range, off-step
    assert rule_broken(duration, 0.0) == "0 is below the minimum, 0.001"
    assert duration.precision == SAVED_DIGITS  # shown and typed to the kick file's precision
