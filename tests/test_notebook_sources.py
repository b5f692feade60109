"""The jupytext sources are stable: opening and saving a notebook in JupyterLab rewrites none of them.

JupyterLab saves a paired notebook through jupytext's contents manager, which writes the
``.ipynb`` and the ``.py`` together. If the committed ``.py`` differs from what jupytext writes
(its header in particular), every save dirties a student's checkout. These tests take that same
path on a copy of the project's notebooks and require the sources to come back byte for byte.
"""

import shutil
from pathlib import Path

import jupytext
import pytest
from helpers import NOTEBOOKS
from jupyter_server.services.contents.largefilemanager import LargeFileManager
from jupytext.sync_contentsmanager import build_sync_jupytext_contents_manager_class

from crawlerlib.course import ACTS

ROOT = Path(__file__).resolve().parents[1]
SOURCES = NOTEBOOKS


@pytest.mark.parametrize("source", SOURCES, ids=[s.stem for s in SOURCES])
def test_py_ipynb_py_round_trip_is_byte_identical(tmp_path, source):
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    config = jupytext.config.load_jupytext_config(str(tmp_path))
    notebook = jupytext.read(source)
    jupytext.write(notebook, tmp_path / "nb.ipynb", config=config)
    jupytext.write(jupytext.read(tmp_path / "nb.ipynb"), tmp_path / "nb.py", fmt="py:percent", config=config)
    assert (tmp_path / "nb.py").read_text() == source.read_text()


def test_saving_through_the_contents_manager_leaves_the_sources_unchanged(tmp_path):
    shutil.copy(ROOT / "pyproject.toml", tmp_path)
    folder = tmp_path / "notebooks"
    shutil.copytree(ROOT / "notebooks", folder)
    manager = build_sync_jupytext_contents_manager_class(LargeFileManager)(root_dir=str(tmp_path))
    for source in SOURCES:
        path = f"notebooks/{source.name}"
        model = manager.get(path, content=True)
        assert model["type"] == "notebook"
        # what a JupyterLab session adds before saving: kernel and widget state, run metadata
        model["content"]["metadata"]["language_info"] = {"name": "python", "version": "3.11"}
        model["content"]["metadata"]["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}}}
        for cell in model["content"]["cells"]:
            cell["metadata"]["execution"] = {"iopub.status.idle": "2026-12-14T00:00:00Z"}
        manager.save(model, path)
        assert (folder / source.name).read_text() == source.read_text(), f"saving {source.name} rewrote it"
        assert (folder / f"{source.stem}.ipynb").exists(), "the paired notebook is written beside it"


@pytest.mark.parametrize("source", [ROOT / "notebooks" / f"{act.notebook}.py" for act in ACTS if not act.is_appendix],
                         ids=lambda p: p.stem)
def test_every_act_teaches_its_words_and_ends_on_a_recap_before_its_claim_check(source):
    text = source.read_text()
    claim_check = text.index("Claim check")
    assert "recap([" in text[:claim_check], "no recap before the claim check"
    assert "check.expect(" in text, "the verdicts are not asserted"
    if source.stem[:2] not in ("01", "02"):
        assert "defined in act 2" in text[:text.index("You will learn")], "no pointer to act 2's glossary"
