"""Plotting and the report from Python: ``Result.plot`` draws channels with matplotlib (an optional
dependency, imported only here), ``report`` writes the command line's figures and HTML page."""

from __future__ import annotations

import importlib
import os
import tempfile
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
    results: Union[str, "os.PathLike[str]", Iterable[Any]],
    path: Union[str, "os.PathLike[str]", None] = None,
    *,
    folder: Union[str, "os.PathLike[str]", None] = None,
) -> Path:
    """Write the report: the paper's figures and one self-contained HTML page (the figures inline).

    It writes the page and, in the results folder, each scenario's ``<scenario>/figures/`` (every
    figure as SVG, PDF and PNG at 300 dpi); nothing else.

    Args:
        results: An output folder as ``ashev run`` or ``Result.write`` makes it
            (``<scenario>/<variant>/summary.json`` and ``channels.csv``), or Results. Results are
            written first into ``folder`` if given (kept, with the figures beside them), else into a
            temporary folder that is removed once the page is written (then only the page is left).
        path: The page to write; default ``<results folder>/report.html`` (required for Results
            without ``folder``).
        folder: Where Results are written (``<scenario>/<variant>/``, as ``Result.write``); not for an
            output folder.

    Returns:
        pathlib.Path: the page.

    Raises:
        ValueError: Results given without ``path`` or ``folder``, an empty list, or ``folder`` given
            with an output folder.
        ScenarioError: a folder with no results, a result without channels.csv, a corrupt summary.json
            (the message names the file).
    """
    # The compiled module (typed by the package's stubs, which this file does not see).
    compiled: Any = importlib.import_module("ashev._ashev")
    if isinstance(results, (str, os.PathLike)):
        if folder is not None:
            raise ValueError("folder is where Results are written; an output folder is reported where it is")
        return Path(compiled._report(str(results), None if path is None else str(path)))
    # Explicitly Any: str is itself an Iterable, and newer mypy keeps it in the narrowed element type.
    items: list[Any] = list(results)
    if not items:
        raise ValueError("no results to report")
    if folder is not None:
        for r in items:
            r.write(folder, formats=["summary", "csv"])
        return Path(compiled._report(str(folder), None if path is None else str(path)))
    if path is None:
        raise ValueError("give the page's path (or a folder to write them into) when reporting Results")
    with tempfile.TemporaryDirectory(prefix="ashev-report-") as scratch:
        for r in items:
            r.write(scratch, formats=["summary", "csv"])
        return Path(compiled._report(scratch, str(path)))
