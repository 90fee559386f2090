#!/usr/bin/env python3
"""Build the built-in drive cycles in maps/cycles/ from the extracted reference data.

Usage (from the workspace root):

    python3 maps/cycles/convert_advisor.py ADVISOR_EXTRACTS_DIR R83_TABLE_DIR [OUT_DIR]

The first argument is the folder holding the ADVISOR extracts (cyc_ece.yaml, cyc_eudc.yaml, cyc_nedc.yaml,
cyc_udds.yaml, cyc_hwfet.yaml); the second the folder holding ece15.csv (UN ECE R83 breakpoints, 4 decimals);
OUT_DIR defaults to the folder of this script. Needs PyYAML.

Output, one CSV per cycle, '#' comment lines first:

* ADVISOR cycles (ece15_advisor, eudc, nedc, udds, hwfet): columns ``time_s,speed_mph``, the mph values exactly as
  stored in the YAML (ADVISOR's own unit). The Rust loader converts with ``km/h = mph * 1.609344`` (exact
  definition of the international mile), so no rounding is added here.
* ece15.csv: columns ``time_s,speed_kmh``, 1 s samples computed with exact rational arithmetic from the
  official R83 breakpoint list and written with full double precision (shortest round-trip repr); checked
  against the 4-decimal reference file.

The run is deterministic: running it again on the same input reproduces the files byte for byte.
"""

import csv
import os
import sys
from fractions import Fraction

import yaml

MPH_TO_KMH = 1.609344

ADVISOR_LICENCE = (
    "ADVISOR licence (advisor/license.txt): permissive MIT-style licence, "
    "Copyright (C) 2002-2011 Alliance for Sustainable Energy, LLC; this notice must be kept. "
    "ADVISOR is a registered trademark of the Alliance for Sustainable Energy, LLC."
)

# (builtin name, yaml file, one-line title)
ADVISOR_CYCLES = [
    ("ece15_advisor", "cyc_ece.yaml", "ECE-15 urban cycle as stored in ADVISOR 2003 (CYC_ECE)"),
    ("eudc", "cyc_eudc.yaml", "Extra Urban Driving Cycle (EUDC) as stored in ADVISOR 2003 (CYC_EUDC)"),
    ("nedc", "cyc_nedc.yaml", "NEDC as assembled by ADVISOR 2003 CYC_NEDC.m: 4 x CYC_ECE + CYC_EUDC"),
    ("udds", "cyc_udds.yaml", "US EPA Urban Dynamometer Driving Schedule as stored in ADVISOR 2003 (CYC_UDDS)"),
    ("hwfet", "cyc_hwfet.yaml", "US EPA Highway Fuel Economy Test as stored in ADVISOR 2003 (CYC_HWFET)"),
]

# UN ECE R83 / Directive 70/220/EEC elementary urban cycle, manual gearbox: (t s, km/h) segment breakpoints,
# as listed in reference/cycles/README.md (cross-checked there against JRC CO2MPAS NEDC.py, 'manual' part).
R83_BREAKPOINTS = [
    (0, 0), (11, 0), (15, 15), (23, 15), (25, 10), (28, 0), (49, 0), (54, 15), (56, 15), (61, 32), (85, 32),
    (93, 10), (96, 0), (117, 0), (122, 15), (124, 15), (133, 35), (135, 35), (143, 50), (155, 50), (163, 35),
    (176, 35), (178, 35), (185, 10), (188, 0), (195, 0),
]


def fmt(x):
    """Shortest decimal that reads back as the same double; integers without '.0'."""
    if float(x).is_integer():
        return str(int(x))
    return repr(float(x))


def trapezoid_km(t, v_kmh):
    return sum((v_kmh[i] + v_kmh[i + 1]) / 2 * (t[i + 1] - t[i]) for i in range(len(t) - 1)) / 3600.0


def write_csv(path, comments, header, rows):
    with open(path, "w", newline="\n", encoding="utf-8") as f:
        for c in comments:
            f.write(("# " + c).rstrip() + "\n")
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(fmt(x) for x in r) + "\n")


def check(cond, msg):
    if not cond:
        sys.exit("convert_advisor.py: check failed: " + msg)


def convert_advisor(advisor_dir, out_dir, name, yaml_file, title):
    with open(os.path.join(advisor_dir, yaml_file), encoding="utf-8") as f:
        y = yaml.safe_load(f)
    t = y["data"]["time_s"]
    mph = y["data"]["speed_mph"]
    kmh_3dp = y["data"]["speed_kmh"]
    s = y["source"]
    summ = y["summary"]
    check(len(t) == len(mph) == len(kmh_3dp) == summ["samples"], f"{yaml_file}: sample counts")
    check(t[0] == 0 and all(t[i + 1] > t[i] for i in range(len(t) - 1)), f"{yaml_file}: time axis")
    check(t[-1] == summ["duration_s"], f"{yaml_file}: duration")
    check(all(v >= 0 for v in mph), f"{yaml_file}: negative speed")
    # The YAML's km/h column is mph * 1.609344 rounded to 3 decimals: confirm our conversion factor.
    check(all(abs(round(m * MPH_TO_KMH, 3) - k) < 1e-9 for m, k in zip(mph, kmh_3dp)), f"{yaml_file}: km/h column")
    kmh = [m * MPH_TO_KMH for m in mph]
    dist_km = trapezoid_km(t, kmh)
    # The YAML summary distance was computed from the 3-decimal km/h column and rounded to 4 decimals; from the
    # exact mph values HWFET gives 16.50655 km (summary 16.5066), so allow 1e-4 km.
    check(abs(dist_km - summ["distance_km_trapezoid"]) < 1e-4, f"{yaml_file}: distance {dist_km}")
    comments = [
        f"{name}: {title}",
        f"description (ADVISOR): {y.get('description', '')}",
        f"source repository: {s['repository']}",
        f"source path: {s['path']}" + (f" (and {s['m_file_path']})" if s.get("m_file_path") else ""),
        f"source commit: {s['commit_added']} (unchanged up to {s['commit_checked_head']})",
        f"source git blob: {s['git_blob']}; {s['advisor_release']}",
    ]
    cc = s.get("cross_check")
    if cc:
        comments.append(f"cross-check: {cc['repository']} {cc['path']} commit {cc['commit_added']}: {cc['result']}")
    cons = y.get("construction")
    if cons:
        comments.append(f"construction: {cons['recipe']} (EUDC from {cons['eudc_source_path']}, blob {cons['eudc_git_blob']})")
    comments += [
        f"extracted from that .mat file as {yaml_file}; written by maps/cycles/convert_advisor.py",
        "licence: " + ADVISOR_LICENCE,
        "units: time_s in s; speed_mph in mph exactly as stored by ADVISOR (cyc_mph column 2, rounded to 6 decimals",
        "  to drop binary float noise); the loader converts km/h = mph * 1.609344 (exact), m/s = km/h / 3.6",
        f"summary: {len(t)} samples, duration {t[-1]} s, max {max(kmh):.3f} km/h, distance {dist_km:.4f} km (trapezoid)",
    ]
    for note in y.get("notes", []):
        comments.append("note: " + " ".join(str(note).split()))
    rows = list(zip(t, mph))
    write_csv(os.path.join(out_dir, f"{name}.csv"), comments, ["time_s", "speed_mph"], rows)
    print(f"{name}: {len(t)} samples, {t[-1]} s, {dist_km:.6f} km, max {max(kmh):.4f} km/h")
    return t, mph


def convert_ece15(cycles_dir, out_dir):
    ref = []
    with open(os.path.join(cycles_dir, "ece15.csv"), encoding="utf-8") as f:
        for row in csv.DictReader(f):
            ref.append((float(row["time_s"]), float(row["speed_kmh"])))
    bp = [(Fraction(a), Fraction(b)) for a, b in R83_BREAKPOINTS]
    rows = []
    for ts in range(0, 196):
        t = Fraction(ts)
        for (t0, v0), (t1, v1) in zip(bp, bp[1:]):
            if t0 <= t <= t1:
                v = v0 + (v1 - v0) * (t - t0) / (t1 - t0)
                break
        rows.append((ts, float(v)))
    check(len(ref) == len(rows), "ece15: sample count vs reference")
    for (tr, vr), (t, v) in zip(ref, rows):
        check(tr == t and abs(vr - v) <= 5e-5 + 1e-12, f"ece15: t={t}: reference {vr}, breakpoints {v}")
    # every breakpoint is a sample, so the 1 s trapezoid equals the exact integral of the breakpoint polyline
    dist_km = float(sum((v0 + v1) / 2 * (t1 - t0) for (t0, v0), (t1, v1) in zip(bp, bp[1:])) / 3600)
    check(abs(dist_km - trapezoid_km([r[0] for r in rows], [r[1] for r in rows])) < 1e-12, "ece15: distance")
    comments = [
        "ece15: ECE-15 elementary urban cycle (UDC), UN ECE Regulation 83 / Directive 70/220/EEC, manual gearbox",
        "source: built from the UN ECE R83 segment breakpoints (t s, km/h), linear between them:",
        "  " + " ".join(f"({a}, {b})" for a, b in R83_BREAKPOINTS),
        "breakpoint list cross-checked against JRC CO2MPAS (JRCSTU/CO2MPAS-TA, co2mpas/model/physical/cycle/NEDC.py,",
        "  commit aefae39e03fbda549abde6053242aaccb00585fc, 'manual' part) and a 4-decimal table of the same cycle (ece15.csv)",
        "  (same samples rounded to 4 decimals); written by maps/cycles/convert_advisor.py with exact rational arithmetic",
        "licence: regulatory data (UN ECE R83 breakpoints), no copyright claimed on the numbers",
        "units: time_s in s; speed_kmh in km/h (full double precision)",
        f"summary: {len(rows)} samples, duration 195 s, max 50 km/h, distance {dist_km:.6f} km (exact)",
    ]
    write_csv(os.path.join(out_dir, "ece15.csv"), comments, ["time_s", "speed_kmh"], rows)
    print(f"ece15: {len(rows)} samples, 195 s, {dist_km:.6f} km, max 50 km/h")


def main(argv):
    if len(argv) not in (3, 4):
        sys.exit(__doc__)
    advisor_dir, cycles_dir = argv[1], argv[2]
    out_dir = argv[3] if len(argv) == 4 else os.path.dirname(os.path.abspath(__file__))
    convert_ece15(cycles_dir, out_dir)
    data = {}
    for name, yaml_file, title in ADVISOR_CYCLES:
        data[name] = convert_advisor(advisor_dir, out_dir, name, yaml_file, title)
    # NEDC (ADVISOR) must be exactly [ECE; ECE; ECE; ECE; EUDC] with time renumbered 0..N-1.
    _, ece = data["ece15_advisor"]
    _, eudc = data["eudc"]
    t_nedc, nedc = data["nedc"]
    check(nedc == ece * 4 + eudc, "nedc != 4 x ece15_advisor + eudc")
    check(t_nedc == list(range(len(nedc))), "nedc time axis")
    print("nedc == 4 x ece15_advisor + eudc (sample by sample)")


if __name__ == "__main__":
    main(sys.argv)
