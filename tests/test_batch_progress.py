"""Progress: counts, elapsed and ETA; a rich bar on a terminal, plain lines otherwise."""

from __future__ import annotations

import io

from ltlmanip.batch._progress import Progress, _clock


class _Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def _row(i, status="task_only"):
    return {"run_id": f"id{i}", "sweep": "s", "seed": i, "status": status, "wall_time": 0.5}


def test_plain_lines_count_statuses_and_estimate_the_rest():
    out = io.StringIO()
    with Progress(4, skipped=2, stream=out) as bar:
        assert bar.eta() is None
        bar.update(_row(0))
        bar.update(_row(1, "timeout"))
        bar.started -= 10.0  # as if 10 s had passed: 5 s per run, 2 of 4 left
        assert 9.9 < bar.eta() < 10.5
    lines = out.getvalue().splitlines()
    assert lines[0] == "resuming: 2 runs already done"
    assert lines[1].startswith("[1/4] id0 s seed=0 task_only 0.50s | task_only=1 | elapsed")
    assert "| task_only=1 timeout=1 |" in lines[2]


def test_a_terminal_gets_a_rich_bar_and_disabled_progress_prints_nothing():
    term = _Terminal()
    with Progress(2, stream=term) as bar:
        bar.update(_row(0))
        bar.update(_row(1))
    assert "2/2" in term.getvalue() and "task_only=2" in term.getvalue()
    quiet = io.StringIO()
    with Progress(1, stream=quiet, enabled=False) as bar:
        bar.update(_row(0))
    assert quiet.getvalue() == "" and bar.done == 1


def test_clock_format():
    assert _clock(None) == "--:--"
    assert _clock(65.4) == "01:05"
    assert _clock(3725) == "1:02:05"
