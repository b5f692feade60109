"""Every act presents as a RISE slideshow: slide metadata on every cell (scripts/slides.py)."""

from pathlib import Path

import jupytext
import pytest
from helpers import NOTEBOOKS

ROOT = Path(__file__).resolve().parents[1]
SOURCES = NOTEBOOKS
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


def test_a_cell_that_only_shows_a_progress_bar_continues_the_slide_before_it():
    import nbformat
    from helpers import load_script

    slides = load_script("slides")
    bar = {"output_type": "display_data", "metadata": {},
           "data": {"application/vnd.jupyter.widget-view+json": {"model_id": "x", "version_major": 2, "version_minor": 0},
                    "text/plain": "PBT long:  40%|████      | 4/10 [00:01<00:01,  3.9run/s]"}}
    table = {"output_type": "display_data", "metadata": {}, "data": {"text/markdown": "| a | b |", "text/plain": "<Markdown>"}}
    a_widget = {"output_type": "display_data", "metadata": {},
                "data": {"application/vnd.jupyter.widget-view+json": {"model_id": "y", "version_major": 2, "version_minor": 0},
                         "text/plain": "VBox(children=(FloatSlider(value=0.3),))"}}
    cell = nbformat.v4.new_code_cell("runs = train()")
    kinds = [slides.slide_type(cell, {"outputs": outputs}, first=False) for outputs in ([bar], [bar, table], [a_widget], [])]
    assert kinds == ["-", "subslide", "subslide", "skip"]
