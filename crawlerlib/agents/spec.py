"""Each agent's hyperparameters, declared once: a frozen dataclass per agent, every field with its
default and its allowed values as data (:mod:`crawlerlib.constraints`).

An agent module declares its spec beside its function::

    @dataclass(frozen=True, kw_only=True)
    class DynaQ(EpsilonGreedy):
        n_planning: int = hyperparameter(50, Interval(int, 0))
        kappa: float = hyperparameter(0.0, Interval(float, 0))

    @agent(DynaQ)
    def dyna_q(mdp, budget, seeds, hp: DynaQ, progress: bool) -> Runs: ...

and :func:`agent` turns the function into the public
``dyna_q(mdp, budget, seeds, *, progress=False, **hyperparameters)``: it refuses positional
hyperparameters and unknown names (``TypeError``, naming them), checks every value once
(:meth:`Hyperparameters.validate`: ``ValueError`` naming the argument, its value and what is allowed)
and passes the checked spec on. ``dyna_q.spec`` is the class: the command line, the sweeps and the
contract tests read the names, defaults and constraints there, and the result's ``config`` records
:meth:`Hyperparameters.as_dict`.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
from dataclasses import dataclass

from .. import _validate
from ..constraints import Interval, Optional
from .schedules import Schedule, constant


def hyperparameter(default, constraint):
    """A spec's field: its default and the constraint every value is checked against."""
    return dataclasses.field(default=default, metadata={"constraint": constraint})


@dataclass(frozen=True)
class ScheduleIn:
    """A number in ``interval`` (taken as a constant schedule), or a :class:`Schedule` whose two ends are in it."""

    interval: Interval

    def check(self, name, value, context=None):
        if not isinstance(value, Schedule):
            return constant(self.interval.check(name, value, context))
        for end_name in ("start", "end"):
            self.interval.check(f"{name} {end_name}", getattr(value, end_name), context)
        return value

    def invalid(self, context=None) -> list:
        low, high = self.interval.bounds(context)
        bad_end = (high + 1) if high is not None else (low - 1)
        return [*self.interval.invalid(context), [0.1], Schedule("linear", bad_end, bad_end, 10)]

    def describe(self) -> str:
        return f"{self.interval.describe()}, or a Schedule"

    def references(self) -> tuple:
        return self.interval.references()


class Hyperparameters:
    """What every agent's spec shares (the spec classes are frozen keyword-only dataclasses of it)."""

    @classmethod
    def fields(cls) -> tuple:
        return dataclasses.fields(cls)

    @classmethod
    def constraints(cls) -> dict:
        """``{name: constraint}`` of every hyperparameter, in the declared order."""
        return {f.name: f.metadata["constraint"] for f in cls.fields()}

    @classmethod
    def defaults(cls) -> dict:
        return {f.name: f.default for f in cls.fields()}

    @classmethod
    def validate(cls, values: dict, *, agent: str = "the agent", **context):
        """The spec of a call's keyword arguments ``values`` (defaults for the others), every value checked.

        ``context`` holds the call's other checked arguments a bound may name (``budget``). A
        constraint whose bound names another hyperparameter is checked after it.
        """
        constraints = cls.constraints()
        unknown = sorted(set(values) - set(constraints))
        if unknown:
            raise TypeError(f"{agent}() got unexpected keyword argument{'s' if len(unknown) > 1 else ''} "
                            f"{', '.join(unknown)}: its hyperparameters are {', '.join(constraints)}")
        given = {**cls.defaults(), **values}
        checked = dict(context)
        # those bounded by another hyperparameter after it (one level is all the specs use)
        order = sorted(constraints, key=lambda name: any(ref in constraints for ref in constraints[name].references()))
        for name in order:
            checked[name] = constraints[name].check(name, given[name], checked)
        return cls(**{name: checked[name] for name in constraints})

    def as_dict(self) -> dict:
        """Every hyperparameter by name, as checked (the ``config`` a result records)."""
        return {f.name: getattr(self, f.name) for f in self.fields()}

    @classmethod
    def signature(cls) -> inspect.Signature:
        """``(mdp, budget, seeds, *, <every hyperparameter>=<default>, progress=False)``."""
        kw = inspect.Parameter.KEYWORD_ONLY
        positional = [inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD) for name in ("mdp", "budget", "seeds")]
        return inspect.Signature(positional + [inspect.Parameter(f.name, kw, default=f.default) for f in cls.fields()]
                                 + [inspect.Parameter("progress", kw, default=False)])


def agent(spec: type[Hyperparameters]):
    """Make ``train(mdp, budget, seeds, hp, progress)`` the agent ``(mdp, budget, seeds, *, progress=False, **hyperparameters)``.

    The budget is checked first (a bound may name it), then every hyperparameter against ``spec``, then
    ``progress``; ``train`` receives the checked budget, the spec instance ``hp`` and the bool.
    """
    def decorate(train):
        name = train.__name__

        @functools.wraps(train)
        def run(mdp, budget, seeds, *positional, progress=False, **hyperparameters):
            if positional:
                names = [f.name for f in spec.fields()][:len(positional)]
                as_keywords = ", ".join(f"{n}={v!r}" for n, v in zip(names, positional))
                raise TypeError(f"{name}() takes its hyperparameters by keyword only: got {len(positional)} positional "
                                f"argument{'s' if len(positional) > 1 else ''} after seeds, "
                                f"{', '.join(map(repr, positional))}; name them, e.g. {name}(mdp, budget, seeds, {as_keywords})")
            budget = _validate.positive_int("budget", budget)
            hp = spec.validate(hyperparameters, agent=name, budget=budget)
            return train(mdp, budget, seeds, hp, _validate.flag("progress", progress))

        run.__signature__ = spec.signature()
        run.spec = spec
        return run

    return decorate


def rate(default):
    """A learning rate in (0, 1], or a Schedule of them."""
    return hyperparameter(default, ScheduleIn(Interval(float, 0.0, 1.0, closed="right")))


def discount(default: float = 0.99):
    """The discount γ in [0, 1)."""
    return hyperparameter(default, Interval(float, 0.0, 1.0, closed="left"))


def probability(default: float):
    """A field in [0, 1]."""
    return hyperparameter(default, Interval(float, 0.0, 1.0))


@dataclass(frozen=True, kw_only=True)
class EpsilonGreedy(Hyperparameters):
    """The tabular ε-greedy learners' shared hyperparameters.

    alpha : float in (0, 1] or Schedule
        Learning rate.
    gamma : float in [0, 1)
        Discount factor.
    eps_start, eps_end, eps_decay : float, float, int
        The linear ε schedule, ε_start → ε_end over ``eps_decay`` steps (default 60 % of the budget),
        then constant. Ignored if ``epsilon`` is given.
    epsilon : Schedule, optional
        Any ε schedule in [0, 1] (see :mod:`crawlerlib.agents.schedules`).
    """

    alpha: float | Schedule = rate(0.5)
    gamma: float = discount()
    eps_start: float = probability(1.0)
    eps_end: float = probability(0.05)
    eps_decay: int | None = hyperparameter(None, Optional(Interval(int, 1)))
    epsilon: Schedule | None = hyperparameter(None, Optional(ScheduleIn(Interval(float, 0.0, 1.0))))
