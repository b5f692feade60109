"""Every numba kernel says what it computes: the kernels are where the algorithms live."""

from __future__ import annotations

import ast
from pathlib import Path

import crawlerlib

PACKAGE = Path(crawlerlib.__file__).parent


def _kernels():
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and any(
                    word in ast.unparse(d) for d in node.decorator_list for word in ("jit", "vectorize")):
                yield path.relative_to(PACKAGE), node


def test_every_numba_kernel_has_a_docstring():
    kernels = list(_kernels())
    assert len(kernels) > 100  # the scan finds them (jit, jit_inline, numba.njit, numba.vectorize)
    missing = [f"{path}:{node.lineno} {node.name}" for path, node in kernels if not ast.get_docstring(node)]
    assert not missing, missing
