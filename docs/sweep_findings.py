#!/usr/bin/env python3
"""The figures of docs/REPRODUCTION.md's issue-13 section: where finding 2 holds (road class x speed)
and finding 3 with balanced fuel. Runs the release CLI on the shipped scenarios and prints markdown.

    python3 docs/sweep_findings.py [OUT]      (OUT defaults to /tmp/ashev_sweeps)

Finding 2's yardstick is the Bumpy-ECE mean positive AS power (the `conventional_active` run of
scenarios/bumpy_ece.yaml): a road-class/speed point "holds" (AS power small on Random-Constant) where its
mean positive AS power is below that. Standard library only: it reads sweep.csv and summary.json.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main() -> int:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/ashev_sweeps")
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "ashev-cli"], cwd=REPO, check=True)
    ashev = REPO / "target" / "release" / "ashev"
    subprocess.run([str(ashev), "run", "scenarios/bumpy_ece.yaml", "scenarios/random_80.yaml",
                    "scenarios/road_class_sweep.yaml", "--formats", "none", "--out", str(out), "-q"],
                   cwd=REPO, check=True)
    variants = ["conventional_passive", "conventional_active", "hev_passive", "hev_active"]
    study = {sc: {v: json.loads((out / sc / v / "summary.json").read_text()) for v in variants}
             for sc in ["bumpy_ece", "random_80"]}
    bumpy = study["bumpy_ece"]
    yard = bumpy["conventional_active"]["active_suspension"]["mean_positive_power_w"]
    rows = list(csv.DictReader((out / "road_class_sweep" / "sweep.csv").open()))
    act = [r for r in rows if r["variant"] == "conventional_active"]
    speeds = sorted({float(r["cycle.constant.speed_kmh"]) for r in act})
    classes = sorted({r["road.iso8608.class"] for r in act})
    print(f"## Finding 2: mean positive AS power, W (Bumpy-ECE: {yard:.2f} W); "
          "`holds` where below Bumpy-ECE's\n")
    print("| class | " + " | ".join(f"{s:g} km/h" for s in speeds) + " |")
    print("|---|" + "---|" * len(speeds))
    for c in classes:
        cells = []
        for s in speeds:
            r = next(r for r in act if r["road.iso8608.class"] == c and float(r["cycle.constant.speed_kmh"]) == s)
            p = float(r["active_suspension.mean_positive_power_w"])
            cells.append(f"{p:.2f} ({'holds' if p < yard else 'flips'})")
        print(f"| {c} | " + " | ".join(cells) + " |")
    print("\n## Finding 3 on the road-class sweep: fuel, active vs passive, L/100 km (HEV: summary's "
          "SOC-corrected fuel, not balanced)\n")
    print("| class | speed km/h | conventional | HEV (corrected) |")
    print("|---|---|---|---|")
    key = lambda r: (r["road.iso8608.class"], float(r["cycle.constant.speed_kmh"]))  # noqa: E731
    by = {(r["variant"], key(r)): r for r in rows}
    up = {"conventional": 0, "hev": 0}
    for k in sorted({key(r) for r in rows}):
        cells = []
        for car, col in [("conventional", "powertrain.fuel_l_per_100km"),
                         ("hev", "powertrain.fuel_l_per_100km_soc_corrected")]:
            p, a = float(by[(f"{car}_passive", k)][col]), float(by[(f"{car}_active", k)][col])
            up[car] += a > p
            cells.append(f"{p:.4f} -> {a:.4f} ({100 * (a - p) / p:+.3f} %)")
        print(f"| {k[0]} | {k[1]:g} | " + " | ".join(cells) + " |")
    n = len({key(r) for r in rows})
    print(f"\nactive > passive: conventional {up['conventional']}/{n}, HEV {up['hev']}/{n}\n")
    print("## Finding 3 with balanced fuel (HEV variants with simulation.soc_balance)\n")
    print("| scenario | variant | runs | SOC start | ΔSOC | fuel L/100 km (balanced) | "
          "SOC-corrected of the balanced run |")
    print("|---|---|---|---|---|---|---|")
    for sc, runs in study.items():
        for v in ["hev_passive", "hev_active"]:
            p = runs[v]["powertrain"]
            b = p["soc_balance"]
            print(f"| {sc} | {v} | {b['runs']} | {b['soc_initial']:.5f} | {b['delta_soc']:+.2e} | "
                  f"{p['fuel_l_per_100km']:.4f} | {p['fuel_l_per_100km_soc_corrected']:.4f} |")
        for v in ["conventional_passive", "conventional_active"]:
            print(f"| {sc} | {v} | – | – | – | {runs[v]['powertrain']['fuel_l_per_100km']:.4f} | – |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
