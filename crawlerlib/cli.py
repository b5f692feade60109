"""The ``crawler`` command line.

* ``crawler solve``: the dynamic-programming facts (v*, the limit cycle, steps to a distance);
* ``crawler train AGENT``: train an agent over several seeds and print max_v, % of v*, t85;
* ``crawler course``: build the course (executes every notebook, writes figures/);
* ``crawler challenge run AGENT.py [--split public|heldout]``: grade an agent against v* and add its row
  to the leaderboard; ``crawler challenge board`` prints the board; ``crawler challenge baselines`` adds
  the course's agents; ``crawler challenge example`` prints the example agent to start from.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from ._validate import MAX_SEEDS
from .agents import REGISTRY
from .agents.spec import ScheduleIn
from .constraints import Interval, Optional, Options
from .metrics import WINDOW
from .parallel import check_environment

#: the command line's agent names: the registry's, with dashes
AGENTS = {name.replace("_", "-"): name for name in REGISTRY}


def _on_the_command_line(constraint):
    """What a hyperparameter's constraint asks of a command-line value: a number (a schedule is Python's,
    and an absent option is the agent's default, so neither a Schedule nor None is typed)."""
    while isinstance(constraint, (Optional, ScheduleIn)):
        constraint = constraint.inner if isinstance(constraint, Optional) else constraint.interval
    return constraint


def _option_type(constraint):
    """argparse's ``type`` or ``choices`` for a constraint; None for one the command line does not take
    (layer widths, a precision, a switch)."""
    constraint = _on_the_command_line(constraint)
    if isinstance(constraint, Interval):
        return dict(type=constraint.kind)
    if isinstance(constraint, Options):
        return dict(choices=sorted({*constraint.values}))
    return None


def agent_options() -> dict:
    """``{hyperparameter: {agent: (its constraint, its default)}}`` for every hyperparameter the command line
    takes, read from the agents' specs (an option absent from the command line leaves the agent's default)."""
    options = {}
    for name, train in REGISTRY.items():
        for field in train.spec.fields():
            constraint = field.metadata["constraint"]
            if _option_type(constraint) is not None:
                options.setdefault(field.name, {})[name.replace("_", "-")] = (constraint, field.default)
    return options


#: what a default of None stands for, in the command line's help
NONE_MEANS = {"eps_decay": "60% of the budget", "epsilon": "the --eps-start … --eps-end schedule",
              "tau": "none (--exploration boltzmann needs one)"}


def _option_help(key: str, by_agent: dict) -> str:
    """The allowed values (where every agent allows the same) and each agent's default."""
    allowed = {_on_the_command_line(constraint).describe() for constraint, _ in by_agent.values()}
    defaults = {}
    for who, (_, value) in by_agent.items():
        shown = NONE_MEANS.get(key, "none") if value is None else repr(value)
        defaults.setdefault(shown, []).append(who)
    text = "; ".join(f"{value} for {', '.join(who)}" for value, who in defaults.items())
    return (f"{allowed.pop()} " if len(allowed) == 1 else "") + f"(default {text})"


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message and exit status 2."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _solve(args) -> int:
    from . import CrawlerMDP, planning

    mdp = CrawlerMDP(n_arm=args.n_arm, n_hand=args.n_hand)
    vi = planning.value_iteration(mdp, gamma=args.gamma)
    cycle = planning.limit_cycle(mdp, vi.policy)
    rewards = planning.rollout(mdp, vi.policy, steps=max(10_000, 4 * mdp.n_states))
    steps = planning.steps_to_distance(rewards, args.distance)
    print(f"crawler {mdp.n_arm} x {mdp.n_hand}: {mdp.n_states} states, {mdp.n_states * mdp.n_actions} pairs")
    print(f"v* (Karp maximum mean cycle)  {planning.max_mean_cycle(mdp):.6f}")
    print(f"value iteration (gamma={args.gamma})  {vi.iterations} sweeps, {vi.seconds * 1000:.1f} ms")
    print(f"greedy limit cycle            {len(cycle)} steps, mean reward {cycle.mean_reward:.6f}")
    print(f"steps to x = {args.distance:g}          {steps if steps is not None else 'never'}")
    return 0


def _train(args) -> int:
    import numpy as np

    from . import CrawlerMDP, agents, metrics, planning

    mdp = CrawlerMDP(n_arm=args.n_arm, n_hand=args.n_hand)
    v_star = planning.max_mean_cycle(mdp)
    train = agents.get(AGENTS[args.agent])
    accepted = train.spec.constraints()
    options = {key: getattr(args, key) for key in agent_options() if getattr(args, key) is not None}
    foreign = sorted(set(options) - set(accepted))
    if foreign:
        raise ValueError(f"--{foreign[0].replace('_', '-')} is invalid for {args.agent}: its options are "
                         + ", ".join(f"--{key.replace('_', '-')}" for key in accepted if key in agent_options()))
    runs = train(mdp, budget=args.budget, seeds=range(args.seeds), progress=True, **options)
    long_enough = args.budget >= WINDOW
    max_v = metrics.max_velocity(runs.rewards) if long_enough else np.full(args.seeds, np.nan)
    t85 = metrics.steps_to_fraction(runs.rewards, v_star) if long_enough else [None] * args.seeds
    print(f"{args.agent} on the {mdp.n_arm} x {mdp.n_hand} crawler, {args.budget:,} steps, v* = {v_star:.4f}")
    print(f"{'seed':>6} {'max_v':>8} {'% of v*':>8} {'t85':>9}")
    for seed, v, t in zip(runs.seeds, max_v, t85):
        print(f"{seed:>6} {v:>8.3f} {100 * v / v_star:>7.1f}% {t if t is not None else 'never':>9}")
    print(f"{'median':>6} {np.median(max_v):>8.3f} {100 * np.median(max_v) / v_star:>7.1f}%")
    return 0


def _course(args) -> int:
    root = Path(__file__).resolve().parents[1]
    script = root / "scripts" / "build.sh"
    if not script.exists():
        print(f"crawler: error: {script} not found; run `crawler course` from a clone of the course", file=sys.stderr)
        return 2
    if args.dry_run:
        print(f"would run: bash {script}")
        return 0
    return subprocess.call(["bash", str(script)])


#: where the held-out split's secret is read from (never from the command line, which other users can see)
SECRET_VARIABLE = "CRAWLER_CHALLENGE_SECRET"


def _split(args):
    from . import challenge

    practice = {key: value for key, value in (("seeds", getattr(args, "seeds", None)), ("budget", getattr(args, "budget", None)))
                if value is not None}
    if args.split == "public":
        return challenge.public_split(**({"seeds": range(practice["seeds"])} if "seeds" in practice else {}),
                                      **({"budget": practice["budget"]} if "budget" in practice else {}))
    if practice:
        raise ValueError(f"--{sorted(practice)[0]} is invalid with --split heldout: the held-out split's seeds and budget "
                         "are the grading's (a practice split is public)")
    import os

    secret = os.environ.get(args.secret_env)
    if not secret:
        raise ValueError(f"--split heldout needs the instructor's secret in the environment variable {args.secret_env} "
                         "(not on the command line, where other users can read it)")
    return challenge.heldout_split(secret)


def _executor(args):
    """None (this machine's cores), or the executor of the dask.distributed scheduler at ``--scheduler``."""
    if not args.scheduler:
        return None
    try:
        from distributed import Client
    except ImportError:
        raise ValueError(f"--scheduler={args.scheduler} needs dask.distributed: pip install 'crawlerlib[cluster]'") from None
    return Client(args.scheduler).get_executor()


def _challenge_run(args) -> int:
    from . import challenge

    limits = challenge.Limits(wall_seconds=args.wall_seconds, cpu_seconds=args.cpu_seconds, memory_mb=args.memory_mb,
                              step_seconds=args.step_seconds, startup_seconds=args.startup_seconds)
    grading = challenge.grade(args.agent, _split(args), limits=limits, executor=_executor(args), progress=True,
                              name=args.name)
    print(grading.report())
    if not args.no_board:
        path = challenge.leaderboard.append(grading.row(), args.board)
        print(f"row added to {path}")
    return 0 if grading.ok else 1


def _challenge_baselines(args) -> int:
    from . import challenge

    split, executor = _split(args), _executor(args)
    for name in challenge.baselines.BASELINES:
        grading = challenge.grade_baseline(name, split, executor=executor, progress=True)
        print(grading.report())
        if not args.no_board:
            challenge.leaderboard.append(grading.row(), args.board)
    return 0


def _challenge_board(args) -> int:
    from . import challenge

    rows, bad = challenge.leaderboard.read(args.board)
    render = challenge.leaderboard.markdown if args.markdown else challenge.leaderboard.table
    print(render(rows, args.split))
    if bad:
        print(f"({bad} unreadable line{'s' if bad > 1 else ''} skipped)", file=sys.stderr)
    return 0


def _challenge_example(args) -> int:
    from . import challenge

    print(challenge.example_path().read_text(), end="")
    return 0


def _positive(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text} is not a positive integer")
    return value


def _seed_count(text):
    value = _positive(text)
    if value > MAX_SEEDS:
        raise argparse.ArgumentTypeError(f"{text} is not an integer in [1, {MAX_SEEDS}] (seeds 0 … N − 1 of one call)")
    return value


def main(argv=None) -> int:
    parser = _Parser(prog="crawler", description="The CS188 crawler, solved and learned.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def resolution(p):
        p.add_argument("--n-arm", type=int, default=36, help="arm buckets (default 36)")
        p.add_argument("--n-hand", type=int, default=52, help="hand buckets (default 52)")

    solve = sub.add_parser("solve", help="print v*, the optimal limit cycle and the steps to a distance")
    resolution(solve)
    solve.add_argument("--gamma", type=float, default=0.99, help="discount for value iteration (default 0.99)")
    solve.add_argument("--distance", type=float, default=500.0, help="distance to reach (default 500)")
    solve.set_defaults(run=_solve)

    train = sub.add_parser("train", help="train an agent over several seeds and print max_v, %% of v*, t85")
    train.add_argument("agent", choices=sorted(AGENTS), help="the agent")
    resolution(train)
    train.add_argument("--budget", type=_positive, default=100_000, help="environment steps per seed (default 100000)")
    train.add_argument("--seeds", type=_seed_count, default=5, help="number of seeds, 0..N-1 (default 5)")
    for key, by_agent in agent_options().items():  # every agent's hyperparameters, from its spec
        constraint = next(iter(by_agent.values()))[0]
        train.add_argument(f"--{key.replace('_', '-')}", default=None, **_option_type(constraint),
                           help=_option_help(key, by_agent).replace("%", "%%"))
    train.set_defaults(run=_train)

    course = sub.add_parser("course", help="build the course: execute every notebook and write figures/")
    course.add_argument("--dry-run", action="store_true", help="print the build command instead of running it")
    course.set_defaults(run=_course)

    challenge = sub.add_parser("challenge", help="the class challenge: grade an agent against v*, show the leaderboard")
    tasks = challenge.add_subparsers(dest="task", required=True, parser_class=_Parser)

    def board_options(p):
        p.add_argument("--board", default=None, help="the leaderboard file (default $CRAWLER_CHALLENGE_BOARD or "
                       "build/challenge/leaderboard.jsonl)")

    def grading_options(p):
        p.add_argument("--split", choices=["public", "heldout"], default="public", help="the split (default public)")
        p.add_argument("--secret-env", default=SECRET_VARIABLE, help=f"the variable holding the held-out split's secret "
                       f"(default {SECRET_VARIABLE})")
        p.add_argument("--scheduler", default=None, help="a dask.distributed scheduler's address (tcp://host:8786): "
                       "run the tasks on its cluster")
        p.add_argument("--no-board", action="store_true", help="do not add the row to the leaderboard")
        board_options(p)

    run = tasks.add_parser("run", help="grade an agent file on a split and add its row to the leaderboard")
    run.add_argument("agent", help="the agent's .py file (defines make_agent; see `crawler challenge example`)")
    run.add_argument("--name", default=None, help="its name on the board (default: the file's name)")
    run.add_argument("--wall-seconds", type=float, default=120.0, help="wall-clock limit of one run (default 120)")
    run.add_argument("--cpu-seconds", type=_positive, default=120, help="CPU-time limit of one run (default 120)")
    run.add_argument("--memory-mb", type=_positive, default=2048, help="memory limit of one run, MiB (default 2048)")
    run.add_argument("--step-seconds", type=float, default=1.0, help="wall-clock budget of one call (default 1)")
    run.add_argument("--startup-seconds", type=float, default=10.0, help="budget of make_agent (default 10)")
    run.add_argument("--seeds", type=_positive, default=None, help="practice: the public crawler on seeds 0..N-1 only "
                     "(ranked apart from the public split)")
    run.add_argument("--budget", type=_positive, default=None, help="practice: steps per seed (at least 1000; ranked apart)")
    grading_options(run)
    run.set_defaults(run=_challenge_run)

    base = tasks.add_parser("baselines", help="grade the course's agents (Q-learning, Dyna-Q, R-MAX) and add their rows")
    grading_options(base)
    base.set_defaults(run=_challenge_baselines)

    board = tasks.add_parser("board", help="print the leaderboard, ranked")
    board.add_argument("--split", default=None, help="only this split (e.g. public)")
    board.add_argument("--markdown", action="store_true", help="as Markdown tables")
    board_options(board)
    board.set_defaults(run=_challenge_board)

    example = tasks.add_parser("example", help="print the example agent (ε-greedy Q-learning) to start from")
    example.set_defaults(run=_challenge_example)

    args = parser.parse_args(argv)
    try:
        check_environment()  # CRAWLERLIB_WORKERS, NUMBA_NUM_THREADS: refused by name, before anything runs
        return args.run(args)
    except KeyboardInterrupt:
        print("crawler: interrupted", file=sys.stderr)
        return 130
    except ValueError as error:
        print(f"crawler: error: {error}", file=sys.stderr)
        return 2
    except Exception as error:  # never a traceback: one line, naming what failed
        print(f"crawler: error: {type(error).__name__}: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
