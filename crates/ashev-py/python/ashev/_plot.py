"""Plotting and the report from Python: ``Result.plot`` draws channels with matplotlib (an optional
dependency, imported only here), ``report`` writes the command line's figures and HTML page."""

from __future__ import annotations

import importlib
import os
from pathlib import Path
from typing import Any, Iterable, Union


def plot(result: Any, *channels: str, ax: Any = None) -> Any:
    """Draw ``channels`` of ``result`` against time on a matplotlib Axes and return it.

    Args:
        result: An ``ashev.Result``.
        *channels: Channel names, e.g. ``"bounce_acc_m_per_s2"`` (see ``result.units``); at least one.
        ax: A matplotlib Axes to draw on; a new figure's when None.

    Raises:
        ImportError: matplotlib is not installed (``pip install matplotlib``).
        ValueError: no channel named.
        KeyError: a name that is not a channel of the result (the message lists them).
    """
    if not channels:
        raise ValueError("name at least one channel, e.g. result.plot('bounce_acc_m_per_s2')")
    units = result.units
    unknown = [c for c in channels if c not in units]
    if unknown:
        raise KeyError(f"no channel {', '.join(unknown)}; channels: {', '.join(units)}")
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("Result.plot needs matplotlib: pip install matplotlib") from e
    if ax is None:
        _, ax = plt.subplots()
    time = result.channel("time_s")
    for name in channels:
        ax.plot(time, result.channel(name), label=f"{result.variant}: {name}")
    ax.set_xlabel("time (s)")
    ylabel = sorted({units[c] for c in channels})
    ax.set_ylabel(", ".join(ylabel))
    ax.legend()
    return ax


def report(
    results: Union[str, "os.PathLike[str]", Iterable[Any]], path: Union[str, "os.PathLike[str]", None] = None
) -> Path:
    """Write the report: the paper's figures as SVG and one self-contained HTML page.

    Args:
        results: An output folder as ``ashev run`` or ``Result.write`` makes it
            (``<scenario>/<variant>/summary.json`` and ``channels.csv``), or Results, which are written
            first into the folder ``<path without suffix>_results`` beside the page.
        path: The page to write; default ``<results folder>/report.html`` (required for Results).

    Returns:
        pathlib.Path: the page.

    Raises:
        ValueError: Results given without ``path``, or an empty list.
        ScenarioError: a folder with no results, a result without channels.csv, a corrupt summary.json
            (the message names the file).
    """
    if isinstance(results, (str, os.PathLike)):
        folder = Path(results)
    else:
        # Explicitly Any: str is itself an Iterable, and newer mypy keeps it in the narrowed element type.
        items: list[Any] = list(results)
        if not items:
            raise ValueError("no results to report")
        if path is None:
            raise ValueError("give the page's path when reporting Results (they are written beside it)")
        page = Path(path)
        folder = page.with_name(page.stem + "_results")
        for r in items:
            r.write(folder, formats=["summary", "csv"])
    # The compiled module (typed by the package's stubs, which this file does not see).
    compiled: Any = importlib.import_module("ashev._ashev")
    return Path(compiled._report(str(folder), None if path is None else str(path)))
