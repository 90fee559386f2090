"""The report from Python: `ashev.report` on an output folder and on Results (the command line's figures
and page), and `Result.plot` drawing channels with matplotlib."""

from __future__ import annotations

import html as html_text
import re
from pathlib import Path

import pytest

import ashev

from conftest import RIDE_BUMP


@pytest.fixture(scope="module")
def ride_results() -> list[ashev.Result]:
    results = ashev.run(ashev.load_scenario(RIDE_BUMP))
    assert isinstance(results, list)
    return results


def test_report_of_results_without_a_folder_leaves_only_the_page(
    ride_results: list[ashev.Result], tmp_path: Path
) -> None:
    # Issue 35: the page is all that is written (the Results go to a temporary folder, removed).
    page = ashev.report(ride_results, tmp_path / "bump.html")
    assert page == tmp_path / "bump.html"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bump.html"]
    html = page.read_text()
    assert 'id="table3-ride_bump"' in html and html.count("<svg") == 5
    with pytest.raises(ValueError, match="folder"):
        ashev.report(tmp_path, folder=tmp_path / "x")


def test_report_of_results_writes_them_into_the_folder_with_every_ride_figure(
    ride_results: list[ashev.Result], tmp_path: Path
) -> None:
    page = ashev.report(ride_results, tmp_path / "bump.html", folder=tmp_path / "bump_results")
    assert page == tmp_path / "bump.html"
    html = page.read_text()
    folder = tmp_path / "bump_results" / "ride_bump"
    figures = sorted(p.stem for p in (folder / "figures").glob("*.svg"))
    # A ride-only study: no engine, no SOC, no torque demand.
    assert figures == [
        "bounce_acceleration_psd",
        "fig07_09_road_and_cycle",
        "fig10_bounce_acceleration",
        "fig11_pitch_acceleration",
        "fig12_13_as_supply_power",
    ]
    assert html.count("<svg") == len(figures)
    assert 'id="table3-ride_bump"' in html
    for r in ride_results:
        assert f"<th>{r.variant}</th>" in html
    # Table 3's Wk RMS cells are the summaries' values to 4 significant digits.
    row = re.search(r"ISO 2631 Wk RMS \(m/s²\)</td>(.*?)</tr>", html_text.unescape(html))
    assert row, "no Wk row in Table 3"
    cells = re.findall(r"<td[^>]*>([^<]*)</td>", row.group(1))
    header = re.search(r"<thead><tr><th>metric</th>(.*?)</tr></thead>", html)
    assert header, "Table 3 has no header"
    columns = re.findall(r"<th>([^<]*)</th>", header.group(1))
    by_name = {r.variant: r for r in ride_results}
    for name, cell in zip(columns, cells):
        if name in by_name:
            want = by_name[name].summary["ride"]["iso2631_wk_rms_m_per_s2"]
            assert float(cell) == pytest.approx(want, rel=1e-3)


def test_report_of_a_folder_and_its_refusals(ride_results: list[ashev.Result], tmp_path: Path) -> None:
    for r in ride_results:
        r.write(tmp_path / "out")
    page = ashev.report(tmp_path / "out")
    assert page == tmp_path / "out" / "report.html" and page.is_file()
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(ashev.AshevError, match="no results"):
        ashev.report(empty)
    with pytest.raises(ValueError, match="path"):
        ashev.report(ride_results)
    with pytest.raises(ValueError, match="no results"):
        ashev.report([], tmp_path / "x.html")


def test_result_plot_draws_each_channel_against_time(ride_results: list[ashev.Result]) -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    active = next(r for r in ride_results if r.variant == "active")
    ax = active.plot("bounce_acc_m_per_s2", "pitch_acc_rad_per_s2")
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == [
        "active: bounce_acc_m_per_s2",
        "active: pitch_acc_rad_per_s2",
    ]
    assert list(lines[0].get_xdata()) == list(active.channel("time_s"))
    assert list(lines[0].get_ydata()) == list(active.channel("bounce_acc_m_per_s2"))
    assert ax.get_xlabel() == "time (s)"
    # Drawing on a given Axes adds to it.
    passive = next(r for r in ride_results if r.variant == "passive")
    assert passive.plot("bounce_acc_m_per_s2", ax=ax) is ax and len(ax.get_lines()) == 3
    with pytest.raises(KeyError, match="no channel nope"):
        active.plot("nope")
    with pytest.raises(ValueError, match="at least one channel"):
        active.plot()
