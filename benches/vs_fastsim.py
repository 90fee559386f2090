#!/usr/bin/env python3
"""ashev against NREL FASTSim 3.1 on UDDS, from one Python process (a peer benchmark, not a test).

FASTSim 3.1 (`pip install fastsim==3.1.0`) drives UDDS with its 2012 Ford Fusion (conventional) and its
2016 Toyota Prius Two (HEV); ashev drives UDDS at 1 s with its small car, conventional and parallel HEV
(`scenarios/pt_udds_hot.yaml`, variants `conventional` and `hev`). Each run's wall time is the median
of `--runs` runs (default 30), each timed from the loaded vehicle and cycle (FASTSim) or the loaded
scenario (ashev) to the finished run:
- FASTSim: `SimDrive(vehicle, cycle)` built and run, with `save_interval = None` (no time series);
- ashev: `ashev.run(scenario, variant, record=False)`, the summary only (no time series).
Both run in this one process, alternating A and B round by round, so machine load hits both alike.

Install FASTSim in a venv of its own (not in CI), with ashev's wheel beside it:

    python3 -m venv /tmp/fastsim-venv
    /tmp/fastsim-venv/bin/pip install fastsim==3.1.0 ./crates/ashev-py
    /tmp/fastsim-venv/bin/python benches/vs_fastsim.py [--runs 30]

Prints the medians, the ratios FASTSim / ashev and the machine's load average; docs/PERFORMANCE.md
records them with the date.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path
from typing import Callable

import ashev
import fastsim as fsim

REPO = Path(__file__).resolve().parents[1]
PAIRS = [("conventional", "2012_Ford_Fusion.yaml", "conventional"), ("HEV", "2016_TOYOTA_Prius_Two.yaml", "hev")]


def fastsim_run(vehicle_file: str) -> Callable[[], float]:
    """One FASTSim run on UDDS of `vehicle_file` (a FASTSim resource)."""
    veh = fsim.Vehicle.from_resource(vehicle_file)
    veh.set_save_interval(None)
    cyc = fsim.Cycle.from_resource("udds.csv")

    def run() -> float:
        sd = fsim.SimDrive(veh, cyc)
        sd.run()
        return 0.0

    return run


def ashev_run(variant: str) -> Callable[[], float]:
    """One ashev run of `variant` of pt_udds_hot, returning its fuel, g."""
    sc = ashev.load_scenario(REPO / "scenarios" / "pt_udds_hot.yaml")

    def run() -> float:
        r = ashev.run(sc, variant, record=False)
        return float(r.summary["powertrain"]["fuel_g"])

    return run


def median_ms(fs: list[Callable[[], float]], runs: int) -> list[float]:
    """Median wall time of each of `fs` over `runs` rounds, ms, the functions alternating in each round."""
    times: list[list[float]] = [[] for _ in fs]
    for f in fs:
        f()  # warm-up: first-call costs (lazy tables, page faults) out of the figures
    for _ in range(runs):
        for i, f in enumerate(fs):
            t0 = time.perf_counter()
            f()
            times[i].append(1e3 * (time.perf_counter() - t0))
    return [statistics.median(t) for t in times]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=30)
    args = ap.parse_args()
    print(f"load average before: {os.getloadavg()}")
    for label, vehicle, variant in PAIRS:
        fs_ms, ashev_ms = median_ms([fastsim_run(vehicle), ashev_run(variant)], args.runs)
        print(
            f"{label}: FASTSim 3.1 {vehicle} {fs_ms:.2f} ms, ashev {variant} {ashev_ms:.2f} ms, "
            f"ratio {fs_ms / ashev_ms:.1f}x (median of {args.runs})"
        )
    print(f"load average after: {os.getloadavg()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
