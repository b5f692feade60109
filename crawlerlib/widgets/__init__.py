"""Classroom widgets (ipywidgets 8): the ε/τ explorer (act 3), the bandit explorer (act 12),
be-the-crawler (act 2) and the schedule explorer (act 7).

Each keeps its computation in plain, tested functions and its view thin; every view draws into
one persistent figure shown through one ``ipywidgets.Image`` (see :mod:`._figure` for why).
"""

from . import bandits, policies
from .views import BanditExplorer, BeTheCrawler, EpsilonTauExplorer, ScheduleExplorer, schedule_curve

__all__ = ["BanditExplorer", "BeTheCrawler", "EpsilonTauExplorer", "ScheduleExplorer", "bandits", "policies",
           "schedule_curve"]
