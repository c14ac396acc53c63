"""Time per named section of the loop (designer.sim.loop_sections)."""

from __future__ import annotations

import time
import types

from designer.sim.loop_sections import Sections


def _module() -> types.SimpleNamespace:
    m = types.SimpleNamespace()

    def inner() -> None:
        time.sleep(0.05)

    def outer() -> int:
        time.sleep(0.005)
        m.inner()
        return 7

    m.inner, m.outer = inner, outer
    return m


def test_a_section_counts_its_own_time_not_that_of_the_sections_it_calls() -> None:
    m = _module()
    originals = (m.inner, m.outer)
    with Sections([(m, "inner", "b"), (m, "outer", "a")]) as sections:
        assert m.outer() == 7
    assert (m.inner, m.outer) == originals  # restored
    assert sections.seconds["b"] >= 0.05
    assert 0.005 <= sections.seconds["a"] < 0.05  # the inner call's 50 ms are not its own


def test_methods_are_timed_and_restored() -> None:
    class Thing:
        def work(self) -> int:
            time.sleep(0.005)
            return 3

    with Sections([(Thing, "work", "w")]) as sections:
        assert Thing().work() == 3
    assert "work" in Thing.__dict__ and not hasattr(Thing.__dict__["work"], "__wrapped__")
    assert sections.seconds["w"] >= 0.004
