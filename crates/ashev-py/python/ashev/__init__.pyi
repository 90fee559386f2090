"""Type stubs of the `ashev` package (checked by `tests/python/test_typing.py`: mypy --strict on the
examples, and mypy's stubtest against the built module)."""

import os
import pathlib
from typing import Any, Callable, Iterable, Sequence, TypedDict, Union, final, overload

import numpy as np
import numpy.typing as npt

__version__: str
STATE_NAMES: list[str]
"""The named states a Python control law is handed (`ashev.run(..., law=f)`), SI units in the names."""
_Law = Callable[[float, dict[str, float], tuple[float, float, float, float]], Sequence[float]]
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

_StrPath = Union[str, os.PathLike[str]]
_ScenarioLike = Union["Scenario", str, os.PathLike[str]]
_Item = Union["Scenario", str, os.PathLike[str], tuple[Union["Scenario", str, os.PathLike[str]], Union[str, None]]]
_FloatArray = npt.NDArray[np.float64]
# progress=: None or False (off), True (a tqdm bar), or progress(done_steps, total_steps).
_Progress = Union[bool, Callable[[int, int], object], None]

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

    jump: list[list[float]]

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
    soc_start: float | None
    soc_end: float | None
    fuel_l_per_100km_soc_corrected: float
    soc_correction_fuel_g: float
    shortage_energy_j: float
    shortage_time_s: float
    engine_deficit_energy_j: float
    trace_miss_s: float
    trace_speed_error_max_m_per_s: float
    catalyst_light_off_s: float | None
    hc_g: float
    co_g: float
    nox_g: float
    engine_on_time_s: float
    engine_mean_efficiency: float
    engine_temp_end_c: float
    catalyst_temp_end_c: float
    battery_voltage_min_v: float | None
    battery_voltage_max_v: float | None
    battery_limited_time_s: float
    as_supply_energy_j: float
    audit: EnergyAudit
    mass: MassSummary

class PowertrainSummary(_PowertrainRequired, total=False):
    """The `powertrain` section of a summary: fuel, emissions, the battery, shortage and the energy audit
    (`soc_balance` only for a balanced HEV run; None: not applicable to this car, or never reached)."""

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

class ShadowedSettingWarning(UserWarning):
    """A setting was written that no run reads (every variant overrides it, or its suspension ignores it)."""

class Mode(TypedDict):
    """One ride mode of a variant (`Scenario.modes`)."""

    label: str
    natural_hz: float
    damped_hz: float
    damping_ratio: float
    shape: list[float]

class AshevError(Exception):
    """Base class of every error ashev raises on purpose."""

class ScenarioError(AshevError):
    """Bad input: a scenario (or a file it names) that cannot be run as written."""

    file: str | None
    field: str | None
    line: int | None
    column: int | None

class SimulationError(AshevError):
    """A run that was accepted as input but failed while running (e.g. the solution diverged)."""

    scenario: str | None
    variant: str | None
    t_s: float | None
    channel: str | None

@final
class Scenario:
    """A scenario file, loaded and checked, that can be inspected, changed and run."""

    @staticmethod
    def from_yaml(text: str, path: _StrPath | None = None) -> Scenario:
        """Check scenario YAML text, as if it were read from the file `path`."""

    @property
    def name(self) -> str:
        """The scenario's name (its `name:`, else the file's stem)."""

    @property
    def path(self) -> str:
        """The file the scenario came from."""

    @property
    def variants(self) -> list[str]:
        """Names of the variants in file order (`["base"]` when the file declares none)."""

    def get(self, path: str, variant: str | None = None) -> Any:
        """Read a setting by its dotted field path (KeyError if there is none)."""

    def set(self, path: str, value: Any, variant: str | None = None) -> None:
        """Change a setting and check the scenario at once (ScenarioError if not allowed)."""

    def modes(self, variant: str) -> list[Mode]:
        """The variant's ride modes (natural and damped frequency, damping ratio, shape), lowest first."""

    def to_yaml(self) -> str:
        """The scenario, with every change, as YAML text."""

    def to_dict(self) -> dict[str, Any]:
        """The scenario as plain Python data (a new dict)."""

    def copy(self) -> Scenario:
        """An independent copy."""

    def __copy__(self) -> Scenario: ...
    def __deepcopy__(self, memo: Any, /) -> Scenario: ...
    def __getitem__(self, path: str, /) -> Any: ...
    def __setitem__(self, path: str, value: Any, /) -> None: ...
    def __contains__(self, path: str, /) -> bool: ...

@final
class Result:
    """The result of running one variant of a scenario."""

    @property
    def spec_yaml(self) -> str:
        """The variant as it ran, as a scenario file of its own (`scenario.yaml`; `ashev run` of it gives
        the same summary). For a loaded result, its folder's scenario.yaml ("" if it has none)."""

    @property
    def scenario(self) -> str:
        """Name of the scenario that was run."""

    @property
    def variant(self) -> str:
        """Name of the variant that was run."""

    @property
    def summary(self) -> Summary:
        """The run's summary: the same dict as `json.load` of its `summary.json`."""

    @property
    def channels(self) -> dict[str, _FloatArray]:
        """Channel name to a 1-D read-only numpy float64 array over the Result's memory (no copy)."""

    @property
    def units(self) -> dict[str, str]:
        """Channel name to its unit, e.g. `m/s^2`."""

    def channel(self, name: str) -> _FloatArray:
        """One channel as a read-only numpy array, no copy (KeyError if there is none)."""

    def to_pandas(self) -> Any:
        """The channels as a `pandas.DataFrame` (ImportError without pandas)."""

    def write(
        self, out_dir: _StrPath, formats: Sequence[str] = ("summary", "csv")
    ) -> pathlib.Path:
        """Write `OUT_DIR/<scenario>/<variant>/`: the `formats` asked for (summary.json, channels.csv,
        channels.mcap), scenario.yaml (when `spec_yaml` is not empty) and provenance.json; returns the
        folder."""

    def plot(self, *channels: str, ax: Any = None) -> Any:
        """Draw channels against time on a matplotlib Axes (new when None) and return it."""

    def __len__(self) -> int: ...

def load_result(path: _StrPath) -> Result:
    """Load a written result folder (`OUT/<scenario>/<variant>/`: summary.json, channels.csv and, if
    there, scenario.yaml as `spec_yaml`)."""

def load_scenario(path: _StrPath) -> Scenario:
    """Load and check a scenario file, or a shipped one as `"builtin:NAME"`."""

@overload
def run(
    scenario: _ScenarioLike,
    variant: str,
    *,
    decimate: int | None = None,
    record: bool = True,
    progress: _Progress = None,
    law: _Law | None = None,
) -> Result: ...
@overload
def run(
    scenario: _ScenarioLike,
    variant: None = None,
    *,
    decimate: int | None = None,
    record: bool = True,
    progress: _Progress = None,
    law: _Law | None = None,
) -> list[Result]: ...
def run_many(
    items: Iterable[_Item],
    threads: int | None = None,
    *,
    decimate: int | None = None,
    record: bool = True,
    progress: _Progress = None,
) -> list[Result]:
    """Run many scenarios on worker threads, with the GIL released; results in input order."""

def maps() -> dict[str, dict[str, str]]:
    """The built-in component maps: kind to {name: description}."""

def cycle(name: str) -> dict[str, _FloatArray]:
    """A built-in drive cycle as arrays: `time_s`, `speed_m_per_s`, `speed_kmh`, `distance_m`."""

def map(name: str) -> dict[str, Any]:  # noqa: A001  (not in __all__: `import *` keeps the builtin)
    """A built-in component map or rule base as the file holds it, numeric lists as numpy arrays."""

def cycles() -> dict[str, str]:
    """The built-in drive cycles: name to description."""

def scenarios() -> dict[str, str]:
    """The shipped scenarios (`load_scenario("builtin:NAME")`): name to description."""

def vehicles() -> dict[str, str]:
    """The built-in vehicles: name to description."""

def version() -> str:
    """The version of the ashev package."""

def _raise_for_test(kind: str) -> None:
    """Test hook, not public API: raise the exception a core error or panic of `kind` maps to."""

def sweep(
    scenario: _ScenarioLike,
    axes: dict[str, Any],
    *,
    metrics: list[str] | None = None,
    executor: Any = None,
    threads: int | None = None,
    raise_on_error: bool = False,
    law: _Law | None = None,
) -> Any:
    """Run every variant at every point of a sweep; a pandas.DataFrame, one row per run (a failed run
    too: metrics NaN, its message in `error`; `raise_on_error=True` raises the first failure instead)."""

def report(
    results: _StrPath | Iterable[Result], path: _StrPath | None = None, *, folder: _StrPath | None = None
) -> pathlib.Path:
    """Write the page and each scenario's figures (in the results folder) from an output folder or from
    Results (written into `folder`, or into a temporary folder removed afterwards)."""

def performance(scenario: _ScenarioLike, variant: str) -> dict[str, Any]:
    """The PNGV performance of one variant: the keys of `performance.json` (None: not reached)."""
