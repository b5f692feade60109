"""Each agent's hyperparameters are declared once, in its spec: keyword only, checked against constraints
declared as data, recorded in the result's config, and read from there by the command line and the sweeps."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from crawlerlib import CrawlerMDP, agents, cli, constraints, hpo
from crawlerlib.agents import spec as specs

SMALL = CrawlerMDP(3, 3)
FAST = {"dqn": dict(hidden=(4,), warmup=10), "model_based": dict(round_steps=25, fit_steps=2, hidden=(4,))}


@pytest.mark.parametrize("name", sorted(agents.REGISTRY))
def test_every_agent_takes_its_hyperparameters_by_keyword_only(name):
    train = agents.REGISTRY[name]
    signature = inspect.signature(train)
    assert list(signature.parameters)[:3] == ["mdp", "budget", "seeds"]
    keyword_only = [p for p in signature.parameters.values() if p.kind is inspect.Parameter.KEYWORD_ONLY]
    assert [p.name for p in keyword_only] == [*train.spec.constraints(), "progress"]
    assert {p.name: p.default for p in keyword_only[:-1]} == train.spec.defaults()
    first = train.spec.fields()[0]
    with pytest.raises(TypeError, match=f"keyword only.*{first.name}="):  # once bound silently to the next parameter
        train(SMALL, 50, [0], first.default)
    with pytest.raises(TypeError, match="alpah"):
        train(SMALL, 50, [0], alpah=0.5)


@pytest.mark.parametrize("name", sorted(agents.REGISTRY))
def test_the_config_records_every_hyperparameter_as_checked(name):
    train = agents.REGISTRY[name]
    runs = train(SMALL, 50, [0], **FAST.get(name, {}))
    hp = train.spec.validate(FAST.get(name, {}), budget=50)
    for key, value in hp.as_dict().items():
        recorded = runs.config[key]
        assert recorded == value or (isinstance(value, float) and np.isnan(value) and np.isnan(recorded)), key
    assert runs.config["budget"] == 50


@pytest.mark.parametrize("name", sorted(agents.REGISTRY))
def test_every_constraint_refuses_what_it_lists_as_invalid_naming_the_argument(name):
    hp = agents.REGISTRY[name].spec
    context = {**hp.defaults(), "budget": 50}
    for key, constraint in hp.constraints().items():
        assert constraint.check(key, hp.defaults()[key], context) is not None or hp.defaults()[key] is None
        for value in constraint.invalid(context):
            with pytest.raises(ValueError, match=key):
                constraint.check(key, value, context)


def test_a_bound_may_name_another_argument_and_is_checked_after_it():
    with pytest.raises(ValueError, match=r"reward_window=51 is invalid: expected an integer in \[1, 50\]"):
        agents.q_learning(SMALL, 50, [0], reward_window=51)
    with pytest.raises(ValueError, match=r"batch=20 is invalid: expected an integer in \[1, 10\]"):  # bounded by buffer
        agents.dqn(SMALL, 50, [0], buffer=10, batch=20)
    interval = constraints.Interval(int, 1, ("buffer", 50_000))
    assert interval.bounds({"buffer": 10}) == (1, 10) and interval.bounds({"buffer": 10**6}) == (1, 50_000)
    assert interval.references() == ("buffer",)


def test_a_schedule_is_checked_at_both_ends():
    ok = agents.schedules.linear(1.0, 0.1, 10)
    assert specs.ScheduleIn(constraints.Interval(float, 0.0, 1.0)).check("epsilon", ok) is ok
    with pytest.raises(ValueError, match="epsilon start=2.0"):
        agents.q_learning(SMALL, 50, [0], epsilon=agents.schedules.linear(2.0, 0.1, 10))
    assert agents.q_learning(SMALL, 50, [0], alpha=0.3).config["alpha"] == agents.schedules.constant(0.3)


def test_the_command_line_offers_every_agents_numeric_hyperparameters_from_the_specs():
    options = cli.agent_options()
    for name, train in agents.REGISTRY.items():
        for field in train.spec.fields():
            takes = not isinstance(field.metadata["constraint"], (constraints.Widths, constraints.FloatType, constraints.Flag))
            assert (name.replace("_", "-") in options.get(field.name, {})) == takes, (name, field.name)
    assert cli.main(["train", "q-learning", "--kappa", "1", "--budget", "2000", "--seeds", "1", "--n-arm", "3",
                     "--n-hand", "3"]) == 2  # an option the agent does not take is refused, not ignored


def test_a_sweep_checks_every_configuration_before_training_any():
    calls = []
    with pytest.raises(ValueError, match=r"configs entry .* is invalid: alpha=2.0 is invalid"):
        hpo.sweep(SMALL, [dict(budget=1000), dict(budget=1000, alpha=2.0)], seeds=[0], progress=False,
                  executor=_Recorder(calls))
    assert calls == []


class _Recorder:
    def __init__(self, calls):
        self.calls = calls

    def submit(self, *args):
        self.calls.append(args)
        raise AssertionError("a task was submitted before every configuration was checked")
