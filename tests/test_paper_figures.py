"""The committed numbers of docs/reproduce-paper.md (docs/figures/*.json, tools/make_paper_figures.sh): made
with the righting lever the document names, and its lever comparison current with them."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
FIGURES = REPO / "docs" / "figures"


def _lever(name: str) -> str:
    result = json.loads((FIGURES / name).read_text(encoding="utf-8"))
    return (result.get("provenance") or result["model"])["lever"]


@pytest.mark.parametrize(
    ("name", "lever"),
    [
        ("fig5_roll_rao.json", "waves"),
        ("fig5_roll_rao_tugger5.json", "waves"),
        ("capability.json", "waves"),
        ("capability_table.json", "waves"),
        ("capability_calm.json", "calm"),
        ("daf.json", "waves"),
        ("simulate.json", "waves"),
    ],
)
def test_each_figure_records_the_lever_the_document_names(name: str, lever: str) -> None:
    assert _lever(name) == lever


def test_the_lever_comparison_is_current() -> None:
    result = subprocess.run(
        [
            sys.executable,
            str(REPO / "tools" / "lever_comparison.py"),
            str(FIGURES / "capability.json"),
            str(FIGURES / "capability_calm.json"),
            "--check",
        ],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stdout + result.stderr
