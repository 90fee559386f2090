"""A control law written in Python (issue 28): `ashev.run(..., law=f)` and `ashev.sweep(..., law=f)`.

Checked against a second formulation of the same law: a Python skyhook at 1 ms equals the built-in
skyhook run sampled at 1 ms (`suspension.sampled: true`) to 1e-12; a law that raises or returns NaN
stops with its message and the time; a law that is not callable is a TypeError naming `law`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import ashev

C_SKY = 2500.0
CORNERS = ("fl", "fr", "rl", "rr")

TEXT = """version: 1
name: own_law
vehicle: {base: small_car}
road: {bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 10.0, tracks: left}}
cycle: {constant: {speed_kmh: 40, duration_s: 4}}
simulation: {dt_s: 0.001, output_decimation: 1}
variants:
  - name: sampled
    suspension: {sampled: true, control: {skyhook: {c_sky_n_s_per_m: 2500}}}
  - name: host
    suspension: {sampled: true, control: {groundhook: {c_gnd_n_s_per_m: 1}}}
  - name: passive
    suspension: {mode: passive}
"""


def skyhook(t_s: float, state: dict[str, float], road_m: tuple[float, ...]) -> list[float]:
    """F_i = -C ż_b,i from the body-corner velocities the law is handed."""
    return [-C_SKY * state[f"body_vel_{c}_m_per_s"] for c in CORNERS]


@pytest.fixture(scope="module")
def scenario() -> ashev.Scenario:
    return ashev.Scenario.from_yaml(TEXT)


def test_a_python_skyhook_equals_the_built_in_sampled_skyhook_to_1e_12(
    scenario: ashev.Scenario,
) -> None:
    built_in = ashev.run(scenario, "sampled")
    calls = []

    def law(t_s: float, state: dict[str, float], road_m: tuple[float, ...]) -> list[float]:
        calls.append(t_s)
        assert set(state) == set(ashev.STATE_NAMES) and len(road_m) == 4
        return skyhook(t_s, state, road_m)

    mine = ashev.run(scenario, "host", law=law)
    assert len(calls) == 4000 and calls[0] == 0.0
    for name in built_in.channels:
        a = np.asarray(built_in.channels[name])
        b = np.asarray(mine.channels[name])
        scale = max(1e-9, float(np.max(np.abs(a))))
        assert float(np.max(np.abs(a - b))) <= 1e-12 * scale, name
    e = built_in.summary["active_suspension"]["energy_j"]
    assert e > 1.0
    assert abs(mine.summary["active_suspension"]["energy_j"] - e) <= 1e-12 * e


def test_the_same_law_in_a_sweep(scenario: ashev.Scenario) -> None:
    pytest.importorskip("pandas")
    df = ashev.sweep(
        scenario,
        {"axes": {"cycle.constant.speed_kmh": [30, 40]}, "variants": ["sampled", "host"]},
        metrics=["active_suspension.energy_j"],
        law=skyhook,
    )
    host = df[df["variant"] == "host"]["active_suspension.energy_j"].to_list()
    sampled = df[df["variant"] == "sampled"]["active_suspension.energy_j"].to_list()
    assert len(host) == 2 and host == pytest.approx(sampled, rel=1e-12)


@pytest.mark.parametrize(
    ("law", "says"),
    [
        (lambda t, s, r: 1.0 / 0.0 if t >= 0.25 else [0.0] * 4, "ZeroDivisionError"),
        (lambda t, s, r: [0.0, math.nan, 0.0, 0.0] if t >= 0.25 else [0.0] * 4, "not finite"),
        (lambda t, s, r: [0.0, 0.0, 0.0], "four forces"),
    ],
)
def test_a_law_that_raises_or_returns_nan_stops_with_its_message_and_the_time(
    scenario: ashev.Scenario, law: Any, says: str
) -> None:
    with pytest.raises(ashev.SimulationError) as e:
        ashev.run(scenario, "host", law=law)
    assert says in str(e.value)
    t = 0.0 if says == "four forces" else 0.25
    assert e.value.t_s == pytest.approx(t, abs=1e-9)
    assert "the control law failed at t = " in str(e.value)


def test_a_law_that_is_not_callable_is_a_type_error_naming_the_argument(
    scenario: ashev.Scenario,
) -> None:
    with pytest.raises(TypeError, match="^law must be a callable"):
        ashev.run(scenario, "host", law=3)  # type: ignore[call-overload]
    with pytest.raises(TypeError, match="^law must be a callable"):
        ashev.sweep(scenario, {"cycle.constant.speed_kmh": [30]}, law="skyhook")  # type: ignore[arg-type]


def test_a_passive_variant_has_no_actuator_for_the_law(scenario: ashev.Scenario) -> None:
    with pytest.raises(ashev.AshevError, match="law"):
        ashev.run(scenario, "passive", law=skyhook)
