#!/usr/bin/env python3
"""Multi-objective design of the active-suspension HEV under vehicle-performance constraints (NSGA-II).

Design variables of the Bumpy-ECE HEV with skyhook (`hev_active` of `scenarios/bumpy_ece.yaml`): the
skyhook gain C_sky, the active car's spring scale, the SOC band of the fuzzy energy manager (its lower
edge and its width) and the motor's power. Objectives, all minimised: the ISO 2631 Wk-weighted RMS of
the body's bounce acceleration, the zero-ΔSOC fuel (`simulation.soc_balance` of the scenario: the run
starts at the SOC that ends where it started) and the actuators' supply energy.
The test mass is built from the parts (docs/MODEL.md §2.5): the motor's mass grows with its power,
unlike the shipped study's unified vehicle.

Constraints (docs/MODEL.md §12's PNGV targets, from `ashev.performance`): the maximum speed at least 85 mph;
each acceleration time (0-60, 40-60, 0-85 mph) at most its PNGV target or, where the study's own HEV
(13.5 kW motor, SOC band 0.6-0.7) misses that target, at most the study HEV's time ("vehicle performance
not sacrificed", the study's criterion). The study's car misses all three acceleration targets and no
point of this search space meets them (its battery limits the motor: see docs/BEYOND.md); the grade
held at 55 mph by the engine alone does not depend on these variables beyond 0.1 %, and this engine
misses the 6.5 % target in every design, so it is reported per point, not constrained.

Every generation's population runs as one `ashev.sweep` (zip of the points) through `--executor`:
`threads` (the core's threads in this process), `process` (a process pool) or `dask` (a Dask
LocalCluster, or `--dask-address` of a running scheduler). Writes the Pareto front to CSV and a plot
to PNG:

    python examples/optimise.py                      # default budget, a few minutes on 2 cores
    python examples/optimise.py --small --out /tmp/o # the CI budget, well under a minute

Needs pymoo and pandas (`pip install pymoo pandas`), matplotlib for the plot, dask and distributed for
`--executor dask`.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import sys
from concurrent.futures import Executor, ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

import ashev

REPO = Path(__file__).resolve().parents[1]
SCENARIO = REPO / "scenarios" / "bumpy_ece.yaml"
VARIANT = "hev_active"

#: Swept keys and their bounds (the SOC band as lower edge and width, so that high > low always).
C_SKY = "suspension.c_sky_n_s_per_m"
SPRING = "suspension.active_spring_scale"
SOC_LOW = "powertrain.parallel_hev.strategy.fuzzy.soc_low"
SOC_HIGH = "powertrain.parallel_hev.strategy.fuzzy.soc_high"
MOTOR = "powertrain.parallel_hev.motor_power_kw"
VARIABLES = ["c_sky_n_s_per_m", "spring_scale", "soc_low", "soc_width", "motor_power_kw"]
LOWER = np.array([500.0, 0.5, 0.45, 0.05, 5.0])
UPPER = np.array([6000.0, 1.0, 0.70, 0.20, 40.0])

#: The objectives: summary paths of the run (zero-ΔSOC fuel: the balanced run's fuel).
OBJECTIVES = {
    "wk_rms_m_per_s2": "ride.iso2631_wk_rms_m_per_s2",
    "fuel_l_per_100km": "powertrain.fuel_l_per_100km",
    "as_energy_j": "active_suspension.energy_j",
}

#: The constrained performance figures: key of `ashev.performance`, PNGV target, `at_most`.
PERFORMANCE = [
    ("accel_0_60mph_s", 12.0, True),
    ("accel_40_60mph_s", 5.3, True),
    ("accel_0_85mph_s", 23.4, True),
    ("max_speed_kmh", 85.0 * 1.609344, False),
]
#: Reported per point, not constrained (see the module docstring).
REPORTED = ["grade_at_55mph_pct"]


def design_values(x: np.ndarray) -> dict[str, float]:
    """The scenario values of one design vector (the SOC band's upper edge from lower edge + width)."""
    return {
        C_SKY: float(x[0]),
        SPRING: float(x[1]),
        SOC_LOW: float(x[2]),
        SOC_HIGH: float(x[2] + x[3]),
        MOTOR: float(x[4]),
    }


def candidate(base: ashev.Scenario, x: np.ndarray) -> ashev.Scenario:
    """The scenario with design `x` applied to the optimised variant."""
    sc = base.copy()
    for key, value in design_values(x).items():
        sc.set(key, value, variant=VARIANT)
    return sc


def limits(base: ashev.Scenario) -> dict[str, tuple[float, bool]]:
    """Each constrained figure's limit: the PNGV target, or the study HEV's value where it misses it."""
    study = ashev.performance(base, VARIANT)
    out: dict[str, tuple[float, bool]] = {}
    for key, target, at_most in PERFORMANCE:
        value = study[key]
        if value is None:
            raise SystemExit(f"error: the study's HEV does not reach {key}; nothing to keep")
        out[key] = (max(target, value), True) if at_most else (min(target, value), False)
    return out


def violations(perf: dict[str, Any], lim: dict[str, tuple[float, bool]]) -> list[float]:
    """pymoo's inequality constraints (≤ 0 is met), one per limit; a figure not reached violates."""
    g = []
    for key, (limit, at_most) in lim.items():
        v = perf[key]
        if v is None:
            g.append(1e3)
        else:
            g.append((v - limit) / limit if at_most else (limit - v) / limit)
    return g


def run_designs(base: ashev.Scenario, X: np.ndarray, executor: Any, workers: int) -> np.ndarray:
    """The objectives of designs `X` (one row each): one `ashev.sweep` of the points, zipped."""
    cols = [design_values(x) for x in X]
    axes = {
        "axes": {key: [c[key] for c in cols] for key in cols[0]},
        "combine": "zip",
        "variants": [VARIANT],
    }
    frame = ashev.sweep(
        base, axes, metrics=list(OBJECTIVES.values()), executor=executor, threads=workers, raise_on_error=True
    )
    # A copy: pymoo's objectives are edited in place (a frame's array can be read-only).
    out: np.ndarray = np.array(frame[list(OBJECTIVES.values())].to_numpy(dtype=float))
    return out


def failed_or(run: Any) -> np.ndarray:
    """`run()`, or a row of NaN if its design's SOC does not balance."""
    try:
        out: np.ndarray = np.asarray(run(), dtype=float)
        return out
    except ashev.SimulationError as e:
        if "SOC not balanced" not in str(e):
            raise
        return np.full((1, len(OBJECTIVES)), np.nan)


def make_executor(kind: str, workers: int, dask_address: str | None) -> tuple[Any, Any]:
    """(executor for ashev.sweep, something to close afterwards)."""
    if kind == "threads":
        return None, None
    if kind == "process":
        ex: Executor = ProcessPoolExecutor(max_workers=workers)
        return ex, ex
    # distributed, pandas and pymoo ship no type hints: held as Any, so `mypy --strict` checks the rest.
    distributed: Any = importlib.import_module("distributed")
    if dask_address:
        client = distributed.Client(dask_address)
        return client.get_executor(), client
    cluster = distributed.LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = distributed.Client(cluster)
    return client.get_executor(), (client, cluster)


def close(handle: Any) -> None:
    """Shut down what make_executor opened."""
    if handle is None:
        return
    for h in handle if isinstance(handle, tuple) else (handle,):
        if isinstance(h, Executor):
            h.shutdown()
        else:
            h.close()


def optimise(args: argparse.Namespace) -> int:
    """Run NSGA-II; write the front (CSV) and its plot (PNG); print a summary."""
    pd: Any = importlib.import_module("pandas")
    NSGA2: Any = importlib.import_module("pymoo.algorithms.moo.nsga2").NSGA2
    Problem: Any = importlib.import_module("pymoo.core.problem").Problem
    minimize: Any = importlib.import_module("pymoo.optimize").minimize

    base = ashev.load_scenario(args.scenario)
    if VARIANT not in base.variants:
        print(f"error: {args.scenario} has no variant `{VARIANT}`", file=sys.stderr)
        return 2
    # The zero-ΔSOC iteration gets more runs than the shipped 8: an unusual SOC band or motor can
    # need them (a design that still does not balance is infeasible, see Design._evaluate).
    base.set("simulation.soc_balance.max_runs", args.balance_runs, variant=VARIANT)
    # A sizing study needs a mass that follows the parts: the shipped study keeps its unified vehicle
    # (`mass: {mode: fixed}`); here the test mass is built from them (docs/MODEL.md §2.5), so a larger
    # motor carries its mass.
    base.set("vehicle.mass.mode", "built_up")
    lim = limits(base)
    # The study's own design, for comparison (its values as the scenario has them).
    soc_low, soc_high = base.get(SOC_LOW, VARIANT), base.get(SOC_HIGH, VARIANT)
    study_x = np.array(
        [base.get(C_SKY, VARIANT), base.get(SPRING, VARIANT), soc_low, soc_high - soc_low, base.get(MOTOR, VARIANT)],
        dtype=float,
    )
    executor, handle = make_executor(args.executor, args.workers, args.dask_address)
    evaluated: list[dict[str, Any]] = []

    class Design(Problem):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__(
                n_var=len(VARIABLES), n_obj=len(OBJECTIVES), n_ieq_constr=len(lim), xl=LOWER, xu=UPPER
            )

        def _evaluate(self, X: np.ndarray, out: dict[str, Any], *a: Any, **k: Any) -> None:
            try:
                F = run_designs(base, X, executor, args.workers)
            except ashev.SimulationError:
                # A design whose SOC does not balance has no zero-ΔSOC fuel: run one by one, and such a
                # design is infeasible (never on the front).
                F = np.vstack([failed_or(lambda x=x: run_designs(base, x[None, :], executor, args.workers))
                               for x in X])
            G = []
            for x, f in zip(X, F):
                perf = ashev.performance(candidate(base, x), VARIANT)
                balanced = bool(np.all(np.isfinite(f)))
                G.append(violations(perf, lim) if balanced else [1e3] * len(lim))
                row = dict(zip(VARIABLES, map(float, x)))
                row.update(zip(OBJECTIVES, map(float, f)))  # NaN where the SOC did not balance
                row.update({key: perf[key] for key in [*lim, *REPORTED]})
                row["meets_constraints"] = balanced and all(g <= 0.0 for g in G[-1])
                evaluated.append(row)
                # pymoo needs numbers: an unbalanced design gets a poor one (it is infeasible anyway).
                f[~np.isfinite(f)] = 1e9
            out["F"] = F
            out["G"] = np.array(G)

    try:
        res = minimize(
            Design(),
            NSGA2(pop_size=args.population),
            ("n_gen", args.generations),
            seed=args.seed,
            verbose=False,
        )
        study_f = run_designs(base, study_x[None, :], executor, args.workers)[0]
    finally:
        close(handle)
    study = dict(zip(VARIABLES, map(float, study_x)))
    study.update(zip(OBJECTIVES, map(float, study_f)))
    out_dir = Path(args.out)
    out_dir.mkdir(parents=True, exist_ok=True)
    front = pd.DataFrame(columns=[*VARIABLES, *OBJECTIVES, *lim, *REPORTED])
    if res.X is not None:
        X = np.atleast_2d(res.X)
        rows = []
        for x in X:
            row = next(r for r in evaluated if np.allclose([r[v] for v in VARIABLES], x))
            row = {k: v for k, v in row.items() if k != "meets_constraints"}
            perf = ashev.performance(candidate(base, x), VARIANT)
            # pymoo returns the least infeasible design when none is feasible: that is no front.
            if all(g <= 0.0 for g in violations(perf, lim)):
                rows.append(row)
        if rows:
            front = pd.DataFrame(rows).sort_values("wk_rms_m_per_s2").reset_index(drop=True)
    csv = out_dir / "pareto_front.csv"
    limits_line = ", ".join(
        f"{k} {'<=' if at_most else '>='} {v:.6g}" for k, (v, at_most) in lim.items()
    )
    with open(csv, "w") as f:
        f.write(f"# constraints met by every row: {limits_line}\n")
        f.write("# the study's design: " + ", ".join(f"{k} {v:.6g}" for k, v in study.items()) + "\n")
        front.to_csv(f, index=False)
    print(f"{len(evaluated)} designs evaluated, {len(front)} on the Pareto front -> {csv}")
    print(f"constraints: {limits_line}")
    print("the study's design: " + ", ".join(f"{k} {v:.4g}" for k, v in study.items()))
    if len(front):
        with pd.option_context("display.width", 200, "display.max_columns", 20):
            print(front[[*VARIABLES, *OBJECTIVES, "accel_0_60mph_s"]].to_string(float_format="%.4g"))
    if not args.no_plot:
        plot(front, pd.DataFrame(evaluated), study, out_dir / "pareto_front.png")
    return 0 if len(front) else 1


def plot(front: Any, everything: Any, study: dict[str, float], png: Path) -> None:
    """Comfort against fuel and against AS energy: every evaluated design whose SOC balanced in grey
    (crosses: it violates a constraint), the front coloured by motor power."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    ok = everything[everything["meets_constraints"]]
    bad = everything[~everything["meets_constraints"]].dropna(subset=list(OBJECTIVES))
    for ax, x in zip(axes, ["fuel_l_per_100km", "as_energy_j"]):
        ax.scatter(bad[x], bad["wk_rms_m_per_s2"], s=8, marker="x", c="0.75", label="violates a constraint")
        ax.scatter(ok[x], ok["wk_rms_m_per_s2"], s=8, c="0.55", label="meets the constraints")
        sc = ax.scatter(
            front[x], front["wk_rms_m_per_s2"], s=28, c=front["motor_power_kw"], cmap="viridis",
            label="Pareto front",
        )
        ax.scatter([study[x]], [study["wk_rms_m_per_s2"]], s=120, marker="*", c="red", label="the study's design")
        ax.set_xlabel({"fuel_l_per_100km": "zero-ΔSOC fuel, L/100 km", "as_energy_j": "AS energy, J"}[x])
        ax.set_ylabel("Wk-weighted bounce RMS, m/s²")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="best")
    fig.colorbar(sc, ax=axes, label="motor power, kW")
    fig.suptitle("Bumpy-ECE HEV with skyhook: NSGA-II front under the performance constraints")
    fig.savefig(png, dpi=110)
    print(f"plot -> {png}")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default=str(SCENARIO), help="a scenario with the variant hev_active")
    p.add_argument("--population", type=int, default=20, help="NSGA-II population (default 20)")
    p.add_argument("--generations", type=int, default=8, help="generations (default 8)")
    p.add_argument("--small", action="store_true", help="the CI budget: population 6, 2 generations")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--balance-runs", type=int, default=20, help="zero-ΔSOC runs allowed (default 20)")
    p.add_argument("--executor", choices=["threads", "process", "dask"], default="threads")
    p.add_argument("--workers", type=int, default=2, help="threads or worker processes (default 2)")
    p.add_argument("--dask-address", default=None, help="a running Dask scheduler (with --executor dask)")
    p.add_argument("--out", default="results/optimise", help="folder for pareto_front.csv and .png")
    p.add_argument("--no-plot", action="store_true")
    args = p.parse_args(argv)
    if args.small:
        args.population, args.generations = 6, 2
    if args.population < 2 or args.generations < 1:
        print("error: --population must be at least 2 and --generations at least 1", file=sys.stderr)
        return 2
    missing = [m for m in ("pymoo", "pandas") if importlib.util.find_spec(m) is None]
    if not args.no_plot and importlib.util.find_spec("matplotlib") is None:
        missing.append("matplotlib (or --no-plot)")
    if missing:
        print(f"error: this example needs {', '.join(missing)}: pip install them", file=sys.stderr)
        return 2
    try:
        return optimise(args)
    except ashev.ScenarioError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
