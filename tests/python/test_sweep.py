"""Issue 13: ashev.sweep (the core's expansion, one DataFrame whichever executor ran it) and pickling
of Scenario and Result (the round trip equals the original)."""

from __future__ import annotations

import concurrent.futures
import pickle
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import ashev

REPO = Path(__file__).resolve().parents[2]

# A short ride-and-powertrain case: 2 s on the bump road, both cars active, powertrain every 10 steps.
SHORT = """
version: 1
name: short
vehicle: {base: small_car}
suspension: {mode: skyhook}
road: {bumps: {}}
cycle: {constant: {speed_kmh: 40, duration_s: 2}}
powertrain: {conventional: {thermal: {start: hot}}}
simulation: {dt_s: 0.001, powertrain_every_n_steps: 10}
variants:
  - name: conventional
  - name: hev
    powertrain: {parallel_hev: {thermal: {start: hot}}}
"""

# 4 gains x 2 spring scales = 8 points, 2 variants: 16 runs.
AXES = {
    "suspension.c_sky_n_s_per_m": [1000, 2000, 3000, 4000],
    "suspension.active_spring_scale": {"linspace": {"start": 0.5, "stop": 1.0, "num": 2}},
}


@pytest.fixture(scope="module")
def short() -> ashev.Scenario:
    return ashev.Scenario.from_yaml(SHORT, str(REPO / "short.yaml"))


@pytest.fixture(scope="module")
def in_process(short: ashev.Scenario):
    return ashev.sweep(short, AXES)


def test_sweep_expands_as_the_yaml_section(short, in_process) -> None:
    df = in_process
    assert len(df) == 16
    assert list(df.columns[:4]) == ["variant", "point", *AXES]
    assert list(df["variant"][:2]) == ["conventional", "hev"]
    assert df["point"][0] == "c_sky_n_s_per_m_1000--active_spring_scale_0p5"
    assert sorted(set(df["suspension.c_sky_n_s_per_m"])) == [1000, 2000, 3000, 4000]
    # The conventional car has no battery: its SOC columns are NaN, the HEV's are numbers.
    conv, hev = df[df["variant"] == "conventional"], df[df["variant"] == "hev"]
    assert conv["powertrain.soc_end"].isna().all() and hev["powertrain.soc_end"].notna().all()
    # A row is the run of that variant at that point: the same as ashev.run of the edited scenario.
    sc = short.copy()
    sc.set("suspension.c_sky_n_s_per_m", 3000, variant="hev")
    sc.set("suspension.active_spring_scale", 1.0, variant="hev")
    r = ashev.run(sc, "hev")
    row = df[(df["variant"] == "hev") & (df["point"] == "c_sky_n_s_per_m_3000--active_spring_scale_1")]
    assert row["ride.iso2631_wk_rms_m_per_s2"].item() == r.summary["ride"]["iso2631_wk_rms_m_per_s2"]
    assert row["powertrain.fuel_l_per_100km"].item() == r.summary["powertrain"]["fuel_l_per_100km"]


def test_sweep_with_a_process_pool_gives_the_same_frame(short, in_process) -> None:
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        df = ashev.sweep(short, AXES, executor=pool)
    assert df.equals(in_process)


def test_sweep_on_a_dask_local_cluster_gives_the_same_frame(short, in_process) -> None:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        df = ashev.sweep(short, AXES, executor=client.get_executor())
    assert len(df) == 16
    assert df.equals(in_process)


def test_sweep_takes_a_path_and_a_variants_pick() -> None:
    path = REPO / "scenarios" / "ride_bump.yaml"
    df = ashev.sweep(path, {"axes": {"suspension.c_sky_n_s_per_m": [1000, 3000]}, "variants": ["active"]},
                     metrics=["active_suspension.energy_j"])
    assert list(df["point"]) == ["c_sky_n_s_per_m_1000", "c_sky_n_s_per_m_3000"]
    assert list(df["variant"]) == ["active", "active"]
    # Without the pick the passive variant, which has no gain, is refused rather than repeated.
    with pytest.raises(ashev.ScenarioError, match=r"variant `passive` does not use"):
        ashev.sweep(path, {"suspension.c_sky_n_s_per_m": [1000, 3000]})


def test_sweep_metrics_and_bad_axes(short) -> None:
    df = ashev.sweep(
        short,
        {"axes": {"suspension.c_sky_n_s_per_m": [1000, 2000]}, "combine": "zip"},
        metrics=["ride.bounce_acc_rms_m_per_s2"],
        threads=1,
    )
    assert list(df.columns) == ["variant", "point", "suspension.c_sky_n_s_per_m", "ride.bounce_acc_rms_m_per_s2", "error"]
    assert df["error"].isna().all()
    with pytest.raises(ashev.ScenarioError, match=r"sweep\.axes\.suspension\.c_skyy.*unknown field"):
        ashev.sweep(short, {"suspension.c_skyy": [1, 2]})
    with pytest.raises(ashev.ScenarioError, match=r"at least one value"):
        ashev.sweep(short, {"suspension.c_sky_n_s_per_m": []})
    with pytest.raises(ashev.ScenarioError, match=r"active_spring_scale.*\(0, 2\]"):
        ashev.sweep(short, {"suspension.active_spring_scale": [3.0]})


def test_scenario_and_result_pickle_round_trip(short) -> None:
    sc = short.copy()
    sc.set("suspension.c_sky_n_s_per_m", 1234.5, variant="hev")
    back = pickle.loads(pickle.dumps(sc))
    assert back == sc
    assert back.to_dict() == sc.to_dict() and back.path == sc.path
    assert back.get("suspension.c_sky_n_s_per_m", variant="hev") == 1234.5
    r = ashev.run(sc, "hev")
    r2 = pickle.loads(pickle.dumps(r))
    assert r2 == r
    assert r2.summary == r.summary and (r2.scenario, r2.variant) == (r.scenario, r.variant)
    assert r2.channels.keys() == r.channels.keys()
    for k, v in r.channels.items():
        assert np.array_equal(r2.channels[k], v)
    assert repr(r2) == repr(r)


# A point that fails only once it runs: the zero-SOC balance cannot reach 1e-9 in its 2 runs (the plan
# checks the values, which are all in range; the failure is the run's).
FAILING = """
version: 1
name: failing
vehicle: {base: small_car}
cycle: {constant: {speed_kmh: 40, duration_s: 20}}
powertrain: {parallel_hev: {thermal: {start: hot}}}
simulation: {soc_balance: {max_runs: 2}}
"""


@pytest.mark.parametrize("executor", ["threads", "pool"])
def test_a_failing_point_is_a_row_with_its_error(tmp_path: Path, executor: str) -> None:
    sc = ashev.Scenario.from_yaml(FAILING, str(tmp_path / "failing.yaml"))
    key = "simulation.soc_balance.tolerance"
    axes = {"axes": {key: [0.1, 1e-9, 0.05]}, "combine": "zip"}
    metrics = ["powertrain.soc_start", "powertrain.soc_end"]

    def sweep(raise_on_error: bool = False) -> Any:
        if executor == "pool":
            with concurrent.futures.ThreadPoolExecutor(2) as pool:
                return ashev.sweep(sc, axes, metrics=metrics, executor=pool, raise_on_error=raise_on_error)
        return ashev.sweep(sc, axes, metrics=metrics, threads=2, raise_on_error=raise_on_error)

    df = sweep()
    assert len(df) == 3
    assert list(df[key]) == [0.1, 1e-9, 0.05]
    good, bad = df.iloc[[0, 2]], df.iloc[1]
    assert good["error"].isna().all()
    assert np.isnan(bad["powertrain.soc_start"]) and np.isnan(bad["powertrain.soc_end"])
    assert "SOC not balanced after 2 runs" in bad["error"]
    # Each good row is the run of that point on its own.
    for i, tol in [(0, 0.1), (2, 0.05)]:
        one = sc.copy()
        one.set(key, tol)
        s = ashev.run(one, record=False)[0].summary["powertrain"]
        assert (df["powertrain.soc_start"][i], df["powertrain.soc_end"][i]) == (s["soc_start"], s["soc_end"])
    # raise_on_error=True: the old behaviour, the failed run's exception.
    with pytest.raises(ashev.SimulationError, match="SOC not balanced after 2 runs"):
        sweep(raise_on_error=True)
