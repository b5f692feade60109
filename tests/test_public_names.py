"""The notebooks use crawlerlib's public names only: no ``from crawlerlib._x``, no ``crawlerlib.x._y``,
no ``module._private`` of a crawlerlib module (a student copies what the notebook shows)."""

import ast

import jupytext
import pytest
from helpers import NOTEBOOKS

SOURCES = NOTEBOOKS


def _private(dotted: str) -> bool:
    return any(part.startswith("_") and not part.startswith("__") for part in dotted.split("."))


def private_names(code: str) -> list[str]:
    """Every private crawlerlib name that ``code`` imports or reads through a crawlerlib module."""
    tree = ast.parse(code)
    found, bound = [], set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "crawlerlib":
                    bound.add((alias.asname or alias.name).split(".")[0])
                    if _private(alias.name):
                        found.append(alias.name)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == "crawlerlib":
            for alias in node.names:
                bound.add(alias.asname or alias.name)
                if _private(f"{node.module}.{alias.name}"):
                    found.append(f"{node.module}.{alias.name}")
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr):
            root = node.value
            while isinstance(root, ast.Attribute):
                root = root.value
            if isinstance(root, ast.Name) and root.id in bound:
                found.append(f"{ast.unparse(node.value)}.{node.attr}")
    return found


def test_the_check_finds_every_kind_of_private_name():
    code = ("from crawlerlib._numba import jit\nimport crawlerlib.agents._core as core\n"
            "from crawlerlib import agents, rng\nagents._core.row_max\nfrom crawlerlib.rng import _GOLDEN\nrng.uniform\n")
    assert private_names(code) == ["crawlerlib._numba.jit", "crawlerlib.agents._core", "crawlerlib.rng._GOLDEN",
                                   "agents._core"]
    assert private_names("import numpy as np\nnp._core\nfrom crawlerlib import parallel, tables\n") == []


@pytest.mark.parametrize("source", SOURCES, ids=[s.stem for s in SOURCES])
def test_no_notebook_uses_a_private_name(source):
    code = "\n".join(c.source for c in jupytext.read(source).cells if c.cell_type == "code")
    code = "\n".join(line for line in code.splitlines() if not line.lstrip().startswith(("%", "!")))  # IPython magics
    assert private_names(code) == []
