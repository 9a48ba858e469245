"""The impact study's collision on real clusters: a fast head-on impact shatters, a slow one breaks nothing.

Two library clusters of 500 disks (seeds 0 and 100), today's model, materials/impact.toml's gap,
rest and contact windows. Measured: at V = 0.08 d/t0 about 70 % of the bonds break (1423 of
about 2000) and at V = 0.001 none beyond the floor of a pair left at rest (0). The test asks for
more than 10 % at the fast speed and nothing above the floor at the slow one: a collision that
did not happen (clusters not thrown, or thrown apart) breaks nothing, and one that breaks bonds
below 2e-3 d/t0 would contradict the measured threshold by a factor of two in speed.
"""
import pytest

from yade_scripts.lib.cli import impact

pytestmark = [pytest.mark.yade]


def test_a_fast_impact_shatters_and_a_slow_one_breaks_nothing():
    spec = impact.load_spec()
    window = impact.window_of(spec, 0.001)
    floor = impact.run_case(spec, "frictvisco", 0, 0.0, 0.0, window)
    slow = impact.run_case(spec, "frictvisco", 0, 0.0, 0.001, window)
    fast = impact.run_case(spec, "frictvisco", 0, 0.0, 0.08, impact.window_of(spec, 0.08))
    assert slow["bonds_broken"] <= floor["bonds_broken"], (slow, floor)
    assert fast["bonds_broken"] > 0.1 * fast["bonds"], fast
    assert fast["fragments_made"] > 0


def test_time_left_costs_each_model_at_its_own_speed():
    """Two models whose cases cost 1 and 20 wall s per simulated t0: what is left is each remaining
    case's window at its own model's speed; a model not timed yet is costed at the dearest speed so
    far and the note says so."""
    timed = [("today", 100.0, 100.0), ("today", 50.0, 50.0), ("dashpots", 10.0, 200.0)]
    left, note = impact.time_left(timed, [("today", 30.0), ("dashpots", 5.0)])
    assert left == pytest.approx(30.0 * 1.0 + 5.0 * 20.0) and note == ""
    left, note = impact.time_left(timed[:2], [("dashpots", 5.0)])
    assert left == pytest.approx(5.0) and "dashpots not timed yet" in note
