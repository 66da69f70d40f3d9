"""Tracked text describes the software as it is: no development history in code, docs or config.

The git log and CHANGELOG.md hold the history. Every other tracked text file is searched for the words
of a work log: a dated work period, a tracker number, a numbered item of a tracker entry, and citations of
the private design note ("spec" followed by a section sign). The patterns are assembled from pieces so
that this file does not match them itself.
"""
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

PATTERNS = [re.compile(p, re.IGNORECASE) for p in (
    r"\bsess" + r"ions?\b",
    r"\b" + "issue" + r" [0-9]+",
    r"\b" + "item" + r" [0-9]+ of\b",
    re.escape("spec" + " \N{SECTION SIGN}"),
)]
HISTORY_FILES = {"CHANGELOG.md"}            # where history belongs
DATA_SUFFIXES = {".npz", ".npy", ".png", ".pdf", ".gz", ".zip"}


def tracked_text_files() -> list[Path]:
    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    top = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--show-toplevel"], capture_output=True, text=True)
    if top.returncode != 0 or Path(top.stdout.strip()).resolve() != ROOT:
        pytest.skip(f"{ROOT} is not the top of a git checkout (installed without .git?)")
    proc = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], capture_output=True, check=True)
    files = []
    for name in proc.stdout.decode().split("\0"):
        path = ROOT / name
        if not name or name in HISTORY_FILES or path.suffix in DATA_SUFFIXES or not path.is_file():
            continue
        if b"\0" in path.read_bytes()[:8192]:
            continue                         # binary
        files.append(path)
    return files


def history_lines(path: Path) -> list[str]:
    text = path.read_text(encoding="utf-8", errors="replace")
    return [f"{path.relative_to(ROOT)}:{number}: {line.strip()[:120]}"
            for number, line in enumerate(text.splitlines(), 1)
            if any(p.search(line) for p in PATTERNS)]


def test_patterns_catch_the_words_they_look_for():
    for line in ("in sess" + "ion 14", "(" + "Issue" + " 9)", "item" + " 3 of the list", "spec" + " \u00a76.4"):
        assert any(p.search(line) for p in PATTERNS), line
    for line in ("pytest_sessionfinish(", "the scan's spec", "issue a warning", "an item of"):
        assert not any(p.search(line) for p in PATTERNS), line


def test_no_development_history_in_tracked_text():
    hits = [hit for path in tracked_text_files() for hit in history_lines(path)]
    assert not hits, ("development history in tracked files (it belongs in the git log or CHANGELOG.md):\n"
                      + "\n".join(hits))
