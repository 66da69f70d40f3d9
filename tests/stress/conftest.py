"""The stress suite: hard cases and bad input, each recorded for the table of docs/reference/reliability.md.

Markers: `stress_quick` (in the default `pytest` run, CI) and `stress_full` (the slow rest; deselected unless
the -m expression names it):

    .venv/bin/python -m pytest tests/stress -m 'stress_quick or stress_full'      # the whole suite
    SPMREPRO_RELIABILITY=docs/reference/reliability.md .venv/bin/python -m pytest tests/stress -m 'stress_quick or stress_full'
                                                  # ... and rewrite that page's table from it

Every case calls `record(item, outcome)` with its class (a key of CLASSES) and what the command gave;
at the end of the pytest run the table of cases is written if SPMREPRO_RELIABILITY names a file.
"""
from __future__ import annotations

import os
import re
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from click.testing import CliRunner

from spmrepro.cli import cli

CLASSES = {
    1: "NaN or inf in a scene's vectors",
    2: "unwritable output",
    3: "a lattice too large for memory",
    4: "a scene name used as a path",
    5: "duplicate YAML key; pressure disc outside the box",
    6: "damaged checkpoint on --resume",
    7: "a directory describes one run",
    8: "pipeline config errors",
    9: "tampered reference files",
    10: "resume with a longer t_end",
    11: "xi below xi_min: tensile instability",
    12: "huge pressure contrast; collapsing time step",
    13: "stress sweep: linear and particle hard cases",
    14: "an option out of range (--threads)",
}
RECORDS: list[dict] = []


@dataclass
class Outcome:
    """What a command gave: exit code, stderr, stdout, and the exception if it was not a clean exit."""

    exit_code: int
    stderr: str
    stdout: str = ""
    exception: BaseException | None = None
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)

    @property
    def first_line(self) -> str:
        lines = [line for line in self.stderr.splitlines() if not line.startswith("spmrepro: warning:")]
        return lines[0] if lines else ""


def spmrepro(*args, cwd=None) -> Outcome:
    """`spmrepro ARGS` in this process (numba caches stay warm); a traceback shows as `exception`."""
    old = Path.cwd()
    start = time.perf_counter()
    try:
        if cwd is not None:
            os.chdir(cwd)
        result = CliRunner().invoke(cli, [str(a) for a in args])
    finally:
        os.chdir(old)
    exception = None if result.exception is None or isinstance(result.exception, SystemExit) else result.exception
    return Outcome(result.exit_code, result.stderr, result.stdout, exception, time.perf_counter() - start)


def tree(root) -> dict:
    """Every file and directory below root with its size and mtime: 'nothing written' compares two of these."""
    root = Path(root)
    return {str(p.relative_to(root)): (p.stat().st_size, p.stat().st_mtime_ns) if p.is_file() else None
            for p in sorted(root.rglob("*"))}


def assert_bad_input(outcome: Outcome, names: str, before: dict | None = None, root=None):
    """Exit 2, one line on stderr naming `names` (a regex), no traceback, and (given `before`) nothing written."""
    assert outcome.exception is None, f"traceback: {outcome.exception!r}"
    assert outcome.exit_code == 2, (outcome.exit_code, outcome.stderr)
    lines = [line for line in outcome.stderr.splitlines() if not line.startswith("spmrepro: warning:")]
    assert len(lines) == 1, outcome.stderr
    assert re.search(names, lines[0]), lines[0]
    if before is not None:
        assert tree(root) == before, "files were written or changed"


@pytest.fixture
def record(request):
    """record(item, outcome, case=None, result=None): add this case to the Reliability table."""
    def add(item: int, outcome: Outcome, case: str | None = None, result: str | None = None):
        RECORDS.append({"item": item, "case": case or request.node.name.removeprefix("test_"),
                        "exit": outcome.exit_code, "message": result or outcome.first_line,
                        "seconds": outcome.seconds,
                        "quick": request.node.get_closest_marker("stress_quick") is not None})
    return add


def pytest_collection_modifyitems(config, items):
    """The slow cases run only when asked for: an -m expression that names stress_full."""
    if "stress_full" in (config.getoption("markexpr") or ""):
        return
    kept, dropped = [], []
    for item in items:
        (dropped if item.get_closest_marker("stress_full") else kept).append(item)
    if dropped:
        config.hook.pytest_deselected(items=dropped)
        items[:] = kept


BEGIN, END = "<!-- reliability: begin (written by tests/stress/conftest.py) -->", "<!-- reliability: end -->"


def _cell(text: str) -> str:
    text = re.sub(r"/tmp/pytest-of-[^/]+/pytest-\d+/[^/ ]+", "TMP", text)   # pytest's temporary directories
    text = text.replace("|", "\\|").replace("\n", " ")
    return text if len(text) <= 200 else text[:197] + "..."


def reliability_table(records: list[dict], outcomes: dict) -> str:
    lines = [BEGIN, "",
             f"Generated by the stress suite (`tests/stress/`, {len(records)} cases; "
             f"{sum(r['quick'] for r in records)} in the quick subset CI runs). "
             "Regenerate with `SPMREPRO_RELIABILITY=docs/reference/reliability.md .venv/bin/python -m pytest tests/stress -m "
             "'stress_quick or stress_full'`.", "",
             "| item | class | cases | exit codes | passed | known failures (xfail) |", "|---|---|---|---|---|---|"]
    by_item = {}
    for r in records:
        by_item.setdefault(r["item"], []).append(r)
    for item, rows in sorted(by_item.items()):
        codes = Counter(r["exit"] for r in rows)
        ok = sum(outcomes.get(r["nodeid"]) == "passed" for r in rows)
        known = sum(outcomes.get(r["nodeid"]) == "xfailed" for r in rows)
        lines.append(f"| {item} | {CLASSES[item]} | {len(rows)} | "
                     f"{', '.join(f'{c}: {n}' for c, n in sorted(codes.items()))} | {ok} | {known} |")
    lines += ["", "| item | case | exit | message (first line of stderr, or the measured result) |", "|---|---|---|---|"]
    for r in sorted(records, key=lambda r: (r["item"], r["case"])):
        lines.append(f"| {r['item']} | {_cell(r['case'])} | {r['exit']} | {_cell(r['message'])} |")
    return "\n".join(lines + ["", END])


_OUTCOMES: Counter = Counter()
_RESULTS: dict = {}


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if report.when == "call" or (report.when == "setup" and report.outcome != "passed"):
        _RESULTS[item.nodeid] = "xfailed" if hasattr(report, "wasxfail") else report.outcome
        for r in RECORDS:
            r.setdefault("nodeid", item.nodeid)


def pytest_sessionfinish():  # pluggy passes only the arguments a hook names
    target = os.environ.get("SPMREPRO_RELIABILITY")
    if not target or not RECORDS:
        return
    path = Path(target)
    text = path.read_text() if path.is_file() else ""
    table = reliability_table(RECORDS, _RESULTS)
    if BEGIN in text and END in text:
        text = text[:text.index(BEGIN)] + table + text[text.index(END) + len(END):]
    else:
        text = text.rstrip("\n") + "\n\n## Reliability\n\n" + table + "\n"
    path.write_text(text)
