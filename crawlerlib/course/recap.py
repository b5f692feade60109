"""An act's recap: what it established, each point backed by a number the act computed."""

from __future__ import annotations


def recap(points) -> str:
    """Show an act's recap: three to five points, each backed by a number the act computed.

    Returns the Markdown it displays (so a test or a script can read it without a notebook).
    """
    if isinstance(points, str) or not all(isinstance(p, str) and p.strip() for p in points):
        raise ValueError(f"points={points!r} is invalid: expected a list of non-empty strings")
    points = list(points)
    if not 3 <= len(points) <= 5:
        raise ValueError(f"points has {len(points)} items, which is invalid: a recap has 3 to 5 points")
    text = "**Recap: what this act established**\n\n" + "\n".join(f"* {p}" for p in points)
    try:
        from IPython.display import Markdown, display

        display(Markdown(text))
    except ImportError:  # pragma: no cover  (IPython is a dependency of the notebooks only)
        print(text)
    return text
