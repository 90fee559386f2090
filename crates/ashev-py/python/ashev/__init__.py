"""ashev: simultaneous simulation of a car's active suspension and its powertrain.

Load a scenario file, change any of its settings and run it::

    import ashev

    sc = ashev.load_scenario("scenarios/ride_bump.yaml")
    sc.set("suspension.c_sky_n_s_per_m", 3000.0, variant="active")
    passive, active = ashev.run(sc)
    print(active.summary["active_suspension"]["energy_j"])
    bounce = active.channels["bounce_acc_m_per_s2"]   # numpy float64 array

``Result.summary`` is exactly the command line's ``summary.json``; ``ashev.run_many`` runs many
scenarios on worker threads with the GIL released. Errors are ``AshevError``: ``ScenarioError`` for bad
input (naming the file, field, line and column), ``SimulationError`` for a run that failed.
"""

from typing import Any, List, Optional, Tuple, TypedDict

from ._ashev import (
    _result_from_state,  # noqa: F401  (unpickles a Result)
    _run_sweep_task,
    _run_sweep_tasks,
    _sweep_plan,
    AshevError,
    Result,
    Scenario,
    ScenarioError,
    ShadowedSettingWarning,
    SimulationError,
    STATE_NAMES,
    __version__,
    _raise_for_test,  # noqa: F401  (a test hook for tests/python, not public API)
    cycle,
    cycles,
    load_result,
    load_scenario,
    map,  # noqa: A004  (ashev.map; kept out of __all__ so `import *` does not hide the builtin)
    maps,
    performance,
    run,
    run_many,
    scenarios,
    vehicles,
    version,
)
from ._plot import report


class RunInfo(TypedDict):
    """The `run` section of a summary: what was run (key names are public interface)."""

    scenario: str
    variant: str
    road: str
    cycle: str
    suspension: str
    powertrain: str
    duration_s: float
    dt_s: float
    powertrain_dt_s: float
    steps: int
    distance_m: float


class RideMetrics(TypedDict):
    """The `ride` section of a summary: ride comfort, road holding and suspension travel."""

    bounce_acc_rms_m_per_s2: float
    bounce_acc_peak_m_per_s2: float
    pitch_acc_rms_rad_per_s2: float
    pitch_acc_peak_rad_per_s2: float
    roll_acc_rms_rad_per_s2: float
    roll_acc_peak_rad_per_s2: float
    iso2631_wk_rms_m_per_s2: float
    tyre_contact_loss_s: float
    tyre_force_min_n: float
    suspension_travel_max_m: float
    suspension_travel_rms_m: float
    damper_energy_j: float
    tyre_force_rms_n: float


class ActiveSuspensionMetrics(TypedDict):
    """The `active_suspension` section of a summary: the actuators' energy and power."""

    energy_j: float
    mean_power_w: float
    mean_positive_power_w: float
    peak_power_w: float
    regenerated_energy_j: float
    net_energy_j: float
    copper_loss_j: float
    force_limited_s: float


class Mode(TypedDict):
    """One ride mode of a variant (`Scenario.modes`)."""

    label: str
    natural_hz: float
    damped_hz: float
    damping_ratio: float
    shape: List[float]


class EnergyAudit(TypedDict):
    """The `powertrain.audit` section of a summary: the energy audit, J (sources, sinks, residual)."""

    fuel_energy_j: float
    battery_chemical_out_j: float
    shortage_j: float
    speed_jump_energy_j: float
    engine_losses_j: float
    motor_losses_j: float
    battery_losses_j: float
    gearbox_losses_j: float
    clutch_slip_losses_j: float
    aero_j: float
    rolling_j: float
    friction_braking_j: float
    accessories_mech_j: float
    accessories_elec_j: float
    as_supply_j: float
    as_regenerated_j: float
    as_regen_lost_j: float
    as_copper_loss_j: float
    kinetic_energy_change_j: float
    surplus_j: float
    engine_brake_work_j: float
    motor_mechanical_j: float
    battery_terminal_j: float
    sources_j: float
    sinks_j: float
    residual_j: float


class _SocBalanceRequired(TypedDict):
    runs: int
    delta_soc: float
    soc_initial: float
    tolerance: float


class SocBalance(_SocBalanceRequired, total=False):
    """The `powertrain.soc_balance` section (with `simulation.soc_balance`): how the balanced start SOC
    was found; `jump` only where no start balanced exactly (`on_jump: nearest`)."""

    jump: List[List[float]]


class MassParts(TypedDict):
    """The parts of a test mass, kg (`powertrain.mass.parts`)."""

    glider_kg: float
    engine_kg: float
    exhaust_kg: float
    gearbox_kg: float
    motor_kg: float
    battery_kg: float
    cargo_kg: float


class MassSummary(TypedDict):
    """The `powertrain.mass` section of a summary: the test mass the run used, kg, its sprung part, and
    what it is made of; `mode` is `built_up` (the sum of the parts) or `fixed` (the ride section's
    masses as written)."""

    mode: str
    test_mass_kg: float
    sprung_mass_kg: float
    parts: MassParts


class _PowertrainRequired(TypedDict):
    kind: str
    engine_map: str
    engine_max_power_kw: float
    duration_s: float
    distance_km: float
    fuel_l_per_100km: float
    fuel_g: float
    hc_g_per_km: float
    co_g_per_km: float
    nox_g_per_km: float
    engine_out_hc_g_per_km: float
    engine_out_co_g_per_km: float
    engine_out_nox_g_per_km: float
    soc_start: Optional[float]
    soc_end: Optional[float]
    fuel_l_per_100km_soc_corrected: float
    soc_correction_fuel_g: float
    shortage_energy_j: float
    shortage_time_s: float
    engine_deficit_energy_j: float
    trace_miss_s: float
    trace_speed_error_max_m_per_s: float
    catalyst_light_off_s: Optional[float]
    hc_g: float
    co_g: float
    nox_g: float
    engine_on_time_s: float
    engine_mean_efficiency: float
    engine_temp_end_c: float
    catalyst_temp_end_c: float
    battery_voltage_min_v: Optional[float]
    battery_voltage_max_v: Optional[float]
    battery_limited_time_s: float
    as_supply_energy_j: float
    audit: EnergyAudit
    mass: MassSummary


class PowertrainSummary(_PowertrainRequired, total=False):
    """The `powertrain` section of a summary: fuel, emissions, the battery, shortage and the energy audit.

    `soc_balance` is there only for a balanced HEV run; a None value is not applicable to this car (an
    HEV value of the conventional car) or never reached (the catalyst's light-off).
    """

    soc_balance: SocBalance


class _SummaryRequired(TypedDict):
    run: RunInfo


class Summary(_SummaryRequired, total=False):
    """A run's summary, as `Result.summary` and `summary.json` hold it (key names are public interface).

    `run` is always there; a part that was not simulated is left out: `ride` and `active_suspension`
    without a road, `powertrain` without a powertrain.
    """

    ride: RideMetrics
    active_suspension: ActiveSuspensionMetrics
    powertrain: PowertrainSummary


__all__ = [
    "ActiveSuspensionMetrics",
    "EnergyAudit",
    "MassParts",
    "MassSummary",
    "AshevError",
    "Result",
    "RideMetrics",
    "RunInfo",
    "Mode",
    "PowertrainSummary",
    "Scenario",
    "ScenarioError",
    "STATE_NAMES",
    "ShadowedSettingWarning",
    "SimulationError",
    "SocBalance",
    "Summary",
    "__version__",
    "cycle",
    "cycles",
    "load_result",
    "load_scenario",
    "maps",
    "performance",
    "report",
    "run",
    "run_many",
    "scenarios",
    "sweep",
    "vehicles",
    "version",
]


def _scenario_from_state(text: str, path: str) -> "Scenario":
    """Unpickle a `Scenario` (its YAML text and path), checked again."""
    return Scenario.from_yaml(text, path)


def _sweep_task(
    job: Tuple[Tuple[str, str, str], List[str], bool],
) -> Tuple[List[Optional[float]], Optional[str]]:
    """Run one sweep task where an executor sends it (a module-level function, so it pickles): the
    metrics' values and None, or (with `raise_on_error` false) no values and the failure's message."""
    task, metrics, raise_on_error = job
    if raise_on_error:
        return _run_sweep_task(task, metrics), None
    try:
        return _run_sweep_task(task, metrics), None
    except AshevError as e:
        return [], str(e)


def _law_sweep_task(
    task: Tuple[str, str, str], metrics: List[str], law: Any, raise_on_error: bool
) -> Tuple[List[Optional[float]], Optional[str]]:
    """One sweep task run with a Python law, on this thread: as `_sweep_task`."""
    if raise_on_error:
        return _run_sweep_task(task, metrics, law), None
    try:
        return _run_sweep_task(task, metrics, law), None
    except AshevError as e:
        return [], str(e)


def sweep(
    scenario: Any,
    axes: Any,
    *,
    metrics: Optional[List[str]] = None,
    executor: Any = None,
    threads: Optional[int] = None,
    raise_on_error: bool = False,
    law: Any = None,
) -> Any:
    """Run every variant of `scenario` at every point of a sweep; one DataFrame row per run.

    The expansion is the core's, as for a `sweep:` section in a scenario file (grid, zip or Latin
    hypercube; names from the values; every point checked before anything runs).

    Args:
        scenario: The scenario, or a scenario file path (all its variants run at every point, or
            those the section's `variants` names).
        axes: The `axes:` mapping, `{"suspension.c_sky_n_s_per_m": [1000, 2000], ...}` (each value a
            list, `{"values": [...]}`, `{"linspace": {...}}`, `{"logspace": {...}}`), or a whole
            section `{"axes": {...}, "combine": "zip" | {"latin_hypercube": {"n": 20, "seed": 1}},
            "variants": [...]}` (`variants`: the declared variants to sweep, default all).
        metrics: Summary paths to report (default: Table 3's, as in `sweep.csv`).
        executor: None to run on the core's threads in this process (GIL released), or any
            `concurrent.futures.Executor` (a `ProcessPoolExecutor`, or a Dask cluster's
            `distributed.Client(...).get_executor()`): each run is sent as a small text task.
        threads: Worker threads when `executor` is None (default: one per CPU core).
        raise_on_error: False (default): a run that fails is a row like the others, its metrics NaN
            and its `error` the message of the exception it raised, as in the command line's
            `sweep.csv`. True: the first failed run (in expansion order) raises, and no frame is
            returned.
        law: None, or a Python control law `law(t_s, state, road_m)` run in place of every run's own
            law, as for `ashev.run` (sampled; the runs go one after the other in this process, so
            not with `executor`).

    Returns:
        pandas.DataFrame: columns `variant`, `point`, the swept keys, the metrics (NaN where a run
        has no such value) and `error` (None for a run that finished), one row per run in expansion
        order; the same frame whichever executor ran it.

    Raises:
        ScenarioError: a bad axis (unknown key, empty list, num < 1, a value out of range, a key a
            variant does not use), located in the sweep section.
        SimulationError: with `raise_on_error`, a run failed.
        TypeError: `law` is not callable.
    """
    import pandas as pd

    if law is not None and not callable(law):
        raise TypeError(
            "law must be a callable law(t_s, state, road_m) returning four forces (N), "
            f"got {type(law).__name__}"
        )
    if law is not None and executor is not None:
        raise ValueError("law runs in this process, one run after the other: give executor=None")

    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    plan = _sweep_plan(scenario, axes, metrics)
    names = plan["metrics"]
    if law is not None:
        rows = [_law_sweep_task(t, names, law, raise_on_error) for t in plan["tasks"]]
    elif executor is None:
        rows = _run_sweep_tasks(plan["tasks"], names, threads, raise_on_error)
    else:
        jobs = [(t, names, raise_on_error) for t in plan["tasks"]]
        rows = list(executor.map(_sweep_task, jobs))
    data: Any = {"variant": plan["variant"], "point": plan["point"]}
    for i, key in enumerate(plan["keys"]):
        data[key] = [v[i] for v in plan["values"]]
    for j, m in enumerate(names):
        data[m] = [
            float("nan") if error is not None or values[j] is None else values[j]
            for values, error in rows
        ]
    data["error"] = [error for _, error in rows]
    return pd.DataFrame(data)


# The namespace holds the API only: the typing names the definitions above needed go.
del Any, List, Optional, Tuple, TypedDict
