"""Ctrl-C and progress (issue 17, item 4): SIGINT during `run`, `run_many` and a sweep raises
KeyboardInterrupt before the runs finish, and `progress=` is told how far they are.

Each case runs in a child process that sends itself SIGINT once the runs are under way (from a timer
thread, as a terminal's Ctrl-C arrives while Python waits in the module). The child reports the time
from the signal to the exception; it is printed, not asserted (no timing assertions in tests: the
machine is shared), and the test checks that the runs had not finished when the exception came.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest

CHILD = textwrap.dedent(
    """
    import json, os, signal, sys, threading, time
    import ashev

    sc = ashev.load_scenario("builtin:ride_bump")
    # One hour at 1 ms: about ten seconds of work, long enough to interrupt.
    sc["cycle.constant.duration_s"] = 3600.0
    seen = []
    sent = []

    def progress(done, total):
        seen.append((done, total))
        if done > 0 and not sent:
            sent.append(time.perf_counter())
            threading.Timer(0.0, os.kill, (os.getpid(), signal.SIGINT)).start()

    def start_timer():
        def fire():
            sent.append(time.perf_counter())
            os.kill(os.getpid(), signal.SIGINT)
        threading.Timer(0.5, fire).start()

    case = sys.argv[1]
    try:
        if case == "run":
            ashev.run(sc, "active", record=False, progress=progress)
        elif case == "run_many":
            ashev.run_many([(sc, "passive"), (sc, "active")], threads=2, record=False, progress=progress)
        elif case == "sweep":
            start_timer()
            axes = {"suspension.c_sky_n_s_per_m": [1000.0, 2000.0]}
            ashev.sweep(sc, {"axes": axes, "variants": ["active"]}, threads=2)
        print(json.dumps({"finished": True}))
    except KeyboardInterrupt:
        after = time.perf_counter()
        print(json.dumps({"finished": False, "latency_s": after - sent[0], "progress": seen[-1:] }))
    """
)


@pytest.mark.parametrize("case", ["run", "run_many", "sweep"])
def test_ctrl_c_raises_keyboard_interrupt_before_the_runs_end(case: str) -> None:
    if case == "sweep":
        pytest.importorskip("pandas")
    p = subprocess.run([sys.executable, "-c", CHILD, case], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert out["finished"] is False, "the run ended before Ctrl-C reached it"
    if out["progress"]:
        done, total = out["progress"][0]
        assert 0 < done < total
    print(f"{case}: KeyboardInterrupt {out['latency_s'] * 1e3:.0f} ms after SIGINT")


def test_progress_is_called_up_to_the_total_and_a_bad_progress_is_refused() -> None:
    import ashev

    seen: list[tuple[int, int]] = []
    r = ashev.run("builtin:ride_bump", "active", record=False, progress=lambda d, t: seen.append((d, t)))
    assert r.summary["run"]["steps"] == seen[-1][0] == seen[-1][1]
    assert all(a[0] <= b[0] for a, b in zip(seen, seen[1:]))
    with pytest.raises(TypeError, match="progress must be None, a bool or a callable"):
        ashev.run("builtin:ride_bump", "active", progress=3)  # type: ignore[call-overload]


def test_an_exception_in_progress_stops_the_run_and_is_raised() -> None:
    import ashev

    def stop(done: int, total: int) -> None:
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        ashev.run("builtin:ride_bump", "active", progress=stop)


def test_record_false_keeps_the_summary_and_no_channels() -> None:
    import ashev

    full = ashev.run("builtin:ride_bump", "active")
    bare = ashev.run("builtin:ride_bump", "active", record=False)
    assert bare.summary == full.summary
    assert bare.channels == {} and len(bare) == 0


def test_progress_true_is_a_tqdm_bar_or_says_tqdm_is_missing() -> None:
    import importlib.util

    import ashev

    if importlib.util.find_spec("tqdm") is None:
        with pytest.raises(ImportError, match="pip install tqdm"):
            ashev.run("builtin:ride_bump", "active", record=False, progress=True)
    else:
        r = ashev.run("builtin:ride_bump", "active", record=False, progress=True)
        assert r.summary["run"]["steps"] > 0
