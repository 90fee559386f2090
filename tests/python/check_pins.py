"""Refuses a Python environment that is not the pinned one: every package installed in it (but pip,
setuptools and ashev itself) must be named in the pins file, at exactly the pinned version.

Usage: python check_pins.py PINS_FILE (run with the venv's own interpreter). Exit 1 with each difference.
"""

from __future__ import annotations

import re
import sys
from importlib import metadata
from pathlib import Path

UNPINNED = {"pip", "setuptools", "ashev"}


def norm(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()


def main() -> int:
    pins: dict[str, str] = {}
    for n, line in enumerate(Path(sys.argv[1]).read_text().splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s;]+)", line)
        if not m:
            print(f"{sys.argv[1]}:{n}: not a `name==version` pin: {line}", file=sys.stderr)
            return 1
        pins[norm(m.group(1))] = m.group(2)
    bad = []
    for dist in metadata.distributions():
        name = norm(dist.metadata["Name"])
        if name in UNPINNED:
            continue
        if name not in pins:
            bad.append(f"{name}=={dist.version} is installed but not pinned")
        elif pins[name] != dist.version:
            bad.append(f"{name}=={dist.version} is installed, the pin is {pins[name]}")
    for b in sorted(bad):
        print(f"error: {b} ({sys.argv[1]})", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
