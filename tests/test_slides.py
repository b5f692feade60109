"""Every act presents as a RISE slideshow: slide metadata on every cell (scripts/slides.py)."""

from pathlib import Path

import jupytext
import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted((ROOT / "notebooks").glob("*.py"))
TYPES = {"slide", "subslide", "fragment", "skip", "-", "notes"}


@pytest.mark.parametrize("source", SOURCES, ids=[s.stem for s in SOURCES])
def test_every_cell_has_a_slide_type_and_the_talk_has_a_sane_length(source):
    cells = jupytext.read(source).cells
    kinds = [cell.metadata.get("slideshow", {}).get("slide_type") for cell in cells]
    assert all(kind in TYPES for kind in kinds), [k for k, c in zip(kinds, cells) if k not in TYPES]
    assert kinds[0] == "slide", "the title opens the talk"
    slides = sum(kind in ("slide", "subslide") for kind in kinds)
    assert 10 <= slides <= 30, f"{slides} slides"
    for cell, kind in zip(cells, kinds):
        text = cell.source
        if cell.cell_type == "code" and text.lstrip().startswith("assert"):
            assert kind == "skip", f"an assertion cell is shown: {text[:60]!r}"
        if cell.cell_type == "code" and (".show()" in text and "widgets." in text):
            assert kind != "skip", f"a widget is hidden from the slideshow: {text[:60]!r}"
        if cell.cell_type == "markdown" and text.lstrip().startswith("## "):
            assert kind == "slide", f"a section does not open a slide: {text[:60]!r}"
