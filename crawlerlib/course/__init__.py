"""The course layer, apart from the RL library: the act registry (:mod:`.acts`), each act's recap,
the claim checks and their one verdict rule (:mod:`.claims`), and the exercises (:mod:`.exercises`).

In a notebook::

    from crawlerlib.course import claims, exercises, recap
"""

from . import claims, exercises
from .acts import ACT_NUMBERS, ACTS, NOTEBOOKS, Act, WidgetMoment
from .recap import recap

__all__ = ["ACTS", "ACT_NUMBERS", "NOTEBOOKS", "Act", "WidgetMoment", "claims", "exercises", "recap"]
