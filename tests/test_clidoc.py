"""docs/reference/cli.md is what the commands' own help says (regenerate: python -m spmrepro.clidoc > docs/reference/cli.md)."""
from pathlib import Path

from spmrepro.clidoc import cli_reference

PAGE = Path(__file__).resolve().parents[1] / "docs" / "reference" / "cli.md"


def test_cli_reference_page_is_current():
    assert PAGE.read_text() == cli_reference(), (
        "docs/reference/cli.md is stale: run `python -m spmrepro.clidoc > docs/reference/cli.md`")


def test_cli_reference_covers_every_command():
    page = cli_reference()
    for path in ("spmrepro", "spmrepro simulate", "spmrepro linear point"):
        assert f"## `{path}`" in page
