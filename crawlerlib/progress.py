"""The progress bar every long computation of the package shows when asked (``progress=True``)."""

from __future__ import annotations


def progress_bar(progress, total, desc: str, unit: str, **options):
    """A tqdm bar over ``total`` ``unit``s, shown if ``progress`` is true (a string is its label);
    otherwise a disabled one, whose ``update`` and ``close`` do nothing."""
    from tqdm.auto import tqdm  # 46 ms to import: with the first bar, not with the package

    return tqdm(total=total, desc=progress if isinstance(progress, str) else desc, unit=unit, leave=False,
                disable=not progress, **options)
