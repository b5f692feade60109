"""Benchmarks (not tests): Q-learning throughput against the C reference loop, the neural agents, planning
timings, the challenge's grading times and harness cost, and each notebook's execution time,
printed side by side in one run.

    bash scripts/bench.sh              # throughput, planning, widgets; cell timings of the last build
    bash scripts/bench.sh --notebooks  # ... executing every notebook first (a fresh build's timings)

The C loop is ``../shared/bench/limit.sh`` when that folder is there (it is not part of the
repository); machines here are shared and noisy, so the ratio measured in the same run is the
number to read, not the absolute speed.
"""

from __future__ import annotations

import argparse
import functools
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

import machine  # beside this script
from common import notebook_jobs

from crawlerlib import CrawlerMDP, agents, metrics, planning

ROOT = Path(__file__).resolve().parents[1]
C_LOOP = ROOT.parent / "shared" / "bench" / "limit.sh"


def best_of(n, fn):
    times = []
    for _ in range(n):
        started = time.perf_counter()
        fn()
        times.append(time.perf_counter() - started)
    return min(times)


def c_loop(steps: int):
    if not C_LOOP.exists():
        return None
    out = subprocess.run(["bash", str(C_LOOP), str(steps)], capture_output=True, text=True, check=True).stdout
    match = re.search(r"steps_per_second (\d+)\s+max_v ([\d.]+)", out)
    return float(match.group(1)), float(match.group(2))


#: the neural and policy-gradient agents of acts 10, 14 and A3 (DQN, the world model) and A2 (REINFORCE, PPO),
#: each a short run of two seeds on the workload its act uses; every one is public API, so the same lines time
#: an older checkout (``PYTHONPATH=<its tree> python scripts/bench.py --only-neural``)
NEURAL = {
    "DQN, angles, (64, 64), 20k steps": lambda big, small: agents.dqn(big, 20_000, [0, 1]),
    "DQN, angles, (32, 32), 20k steps": lambda big, small: agents.dqn(big, 20_000, [0, 1], hidden=(32, 32)),
    "DQN, one-hot, (32, 32), 20k steps": lambda big, small: agents.dqn(big, 20_000, [0, 1], hidden=(32, 32),
                                                                       features="one_hot"),
    "world model as simulator, 6k steps": lambda big, small: agents.world_model.model_based(
        big, 6000, [0, 1], use="plan", round_steps=3000, fit_steps=200, trust_seen=True),
    "REINFORCE, angles, 9×13, 50k steps": lambda big, small: agents.reinforce(small, 50_000, [0, 1], features="angles",
                                                                             lr=0.2),
    "PPO, angles, 9×13, 50k steps": lambda big, small: agents.ppo(small, 50_000, [0, 1], features="angles", lr=0.2),
    "PPO, one-hot, 9×13, 50k steps": lambda big, small: agents.ppo(small, 50_000, [0, 1], features="one_hot", lr=0.2),
}


def neural(c_steps_per_second: float | None) -> None:
    """Best of three of each :data:`NEURAL` run, in seconds and in C-loop steps (the time the C loop takes for
    that many steps, measured in the same run): the second is the number to compare across machines."""
    big, small = CrawlerMDP(), CrawlerMDP(9, 13)
    print("Neural and policy-gradient agents, two seeds each (acts 10, 14, A2, A3)")
    for name, run in NEURAL.items():
        run(big, small)  # compile or load the cache
        seconds = best_of(3, functools.partial(run, big, small))
        unit = f"   {seconds * c_steps_per_second / 1e6:7.1f} M C-loop steps" if c_steps_per_second else ""
        print(f"  {name:<40} {seconds:7.3f} s{unit}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2_000_000, help="Q-learning steps per run (default 2M)")
    parser.add_argument("--notebooks", action="store_true", help="also execute and time every notebook")
    parser.add_argument("--only-neural", action="store_true", help="only the neural agents' timings (see NEURAL)")
    args = parser.parse_args()

    mdp = CrawlerMDP()
    B = args.steps
    if args.only_neural:
        reference = c_loop(B)
        neural(reference[0] if reference else None)
        return 0
    recipe = dict(alpha=0.5, gamma=0.99)  # the C loop's recipe: ε 1 → 0.05 over 60 %, random ties
    agents.q_learning(mdp, 1000, seeds=[0], **recipe)  # compile or load the cache
    # ours and the C loop take turns, so a drift in the machine's speed (it is shared) affects both alike;
    # each round is the best of three runs of each (limit.sh runs the C loop three times)
    ones, references = [], []
    for _ in range(3):
        ones.append(best_of(3, lambda: agents.q_learning(mdp, B, seeds=[1], **recipe)))
        references.append(c_loop(B))
    one = min(ones)
    reference = None if references[0] is None else max(references)
    n_pop = 8
    pop = best_of(2, lambda: agents.q_learning(mdp, B, seeds=range(n_pop), **recipe))
    ours_max_v = metrics.max_velocity(agents.q_learning(mdp, B, seeds=[1], **recipe).rewards)[0]

    print(f"Q-learning, 36×52 crawler, {B:,} steps per run")
    print(f"  crawlerlib, 1 run            {B / one / 1e6:7.1f} M steps/s   (max_v {ours_max_v:.3f})")
    print(f"  crawlerlib, {n_pop} runs, all cores {n_pop * B / pop / 1e6:7.1f} M steps/s")
    if reference:
        c_sps, c_max_v = reference
        print(f"  C reference loop, 1 run      {c_sps / 1e6:7.1f} M steps/s   (max_v {c_max_v:.3f})")
        print(f"  ratio crawlerlib / C, 1 run  {B / one / c_sps:7.2f}   (budget: >= 0.90)")
    else:
        print(f"  C reference loop not found at {C_LOOP}: no ratio")

    planning.value_iteration(mdp)
    planning.max_mean_cycle(CrawlerMDP(9, 13))
    vi = planning.value_iteration(mdp, gamma=0.99, tol=1e-8)
    karp = best_of(3, lambda: planning.max_mean_cycle(mdp))
    probe = best_of(3, lambda: planning.determinism_probe(mdp, 500_000))
    neural(reference[0] if reference else None)

    print("Planning, 36×52 crawler")
    print(f"  value iteration γ=0.99 tol 1e-8   {vi.iterations} sweeps   {vi.seconds * 1000:7.1f} ms")
    print(f"  Karp maximum mean cycle           {karp * 1000:7.1f} ms")
    print(f"  determinism probe, 500k steps     {probe * 1000:7.1f} ms")

    print("Widgets (one control change → recomputed and redrawn; budget < 100 ms)")
    from crawlerlib import widgets

    def interaction(name, control_changes):
        best = min(best_of(1, change) for change in control_changes)
        print(f"  {name:<36} {best * 1000:7.0f} ms")

    explorer, bandit = widgets.EpsilonTauExplorer(), widgets.BanditExplorer()
    crawler, schedule = widgets.BeTheCrawler(mdp), widgets.ScheduleExplorer(mdp)
    interaction("ε/τ explorer: move τ", [lambda v=v: setattr(explorer.tau, "value", v) for v in (0.01, 0.1, 1.0)])
    interaction("ε/τ explorer: move ε", [lambda v=v: setattr(explorer.epsilon, "value", v) for v in (0.2, 0.5, 0.9)])
    interaction("bandit explorer: move c", [lambda v=v: setattr(bandit.c, "value", v) for v in (0.5, 1.5, 2.5)])
    interaction("bandit explorer: new arm set", [bandit.new_arms.click] * 3)
    interaction("be the crawler: press a button", [lambda: crawler.buttons[3].click()] * 3)
    interaction("schedule explorer: move ε decay", [lambda v=v: setattr(schedule.decay, "value", v) for v in (20_000, 40_000, 60_000)])

    from crawlerlib import challenge
    from crawlerlib.challenge import harness

    split = challenge.public_split()
    example = challenge.grade(challenge.example_path(), split)
    reference = challenge.grade(challenge.bundled("reference"), split)
    cost = min(harness.harness_cost(mdp) for _ in range(3))
    per_step = statistics.median(s.loop_seconds for s in example.scores) / split.variants[0].budget
    print(f"Challenge, public split ({len(split.runs)} runs of {split.variants[0].budget:,} steps, a process each)")
    print(f"  grading the example agent (pure Python)  {example.wall_seconds:7.1f} s   (budget: <= 60 s)")
    print(f"  grading the reference agent              {reference.wall_seconds:7.1f} s   "
          f"(median t85 {reference.summaries[0].t85.median:,.0f}; the study's R-MAX 7,595)")
    print(f"  the harness's own cost per step          {cost * 1e6:7.2f} µs  (the example's loop: {per_step * 1e6:.1f} µs a step)")

    if args.notebooks:
        sys.stdout.flush()
        subprocess.run([sys.executable, str(ROOT / "scripts" / "notebooks.py"), "run"], check=True)
    probe_now = statistics.median(machine.probe() for _ in range(5))  # the build's figure is a median over notebooks
    report_cells(ROOT / "build" / "executed" / "cell_timings.json", probe_now=probe_now)
    return 0


def report_cells(path: Path, probe_now: float | None = None) -> None:
    """Per-notebook totals and the slowest ten cells, from the timings the last notebook run wrote,
    and how fast the machine was while the acts ran (``machine.json`` beside them) against ``probe_now``."""
    import json

    if not path.exists():
        print(f"Notebook cells: no timings at {path} (run the test command, the build, or --notebooks)")
        return
    cells = json.loads(path.read_text())
    acts = {name: sum(c["seconds"] for c in rows) for name, rows in cells.items() if name[:2].isdigit()}
    appendices = {name: sum(c["seconds"] for c in rows) for name, rows in cells.items() if not name[:2].isdigit()}
    print(f"Notebook cells (from {path.relative_to(ROOT)}; budgets: no cell > 5 s, the acts <= 90 s, each appendix <= 30 s)")
    for name, total in {**acts, **appendices}.items():
        print(f"  {name:<34} {total:6.1f} s   slowest cell {max(c['seconds'] for c in cells[name]):5.1f} s")
    print(f"  {'all acts':<34} {sum(acts.values()):6.1f} s")
    jobs = notebook_jobs(path.parent)
    if jobs > 1:
        print(f"  (measured with {jobs} notebooks side by side, as the test command runs them: slower than a class's one "
              "at a time; `bash scripts/bench.sh --notebooks` times them one at a time)")
    readings = path.with_name("machine.json")
    during = machine.summarize(json.loads(readings.read_text()), acts) if readings.exists() else None
    if during:
        speed = "" if not probe_now else (f"; now {probe_now:.1f}, a ratio of {during['probe'] / probe_now:.2f} "
                                          "(below 1: the machine was slower during the build)")
        stolen = during["steal_percent"]
        steal = "no steal accounting" if stolen is None else f"the host stole {stolen:.1f} % of the CPU time"
        print(f"  the machine while the acts ran: Q-learning at {during['probe']:.1f} M steps/s (median over the acts){speed}; "
              f"{steal}")
    print("  slowest ten cells:")
    ranked = sorted(((c["seconds"], name, c["cell"], c["first_line"]) for name, rows in cells.items() for c in rows), reverse=True)
    for seconds, name, cell, first_line in ranked[:10]:
        print(f"    {seconds:5.1f} s  {name} cell {cell:<3} {first_line[:60]}")
    silent = [f"{name} cell {cell} ({seconds:.1f} s)" for seconds, name, cell, _ in ranked
              if seconds > 2.0 and not _shows_progress(path.parent / f"{name}.ipynb", cell)]
    print(f"  cells over 2 s without a progress bar: {', '.join(silent) or 'none'}")


@functools.cache
def _code_cells(notebook: Path) -> list:
    """The code cells of an executed notebook (none if it is missing), read once per notebook."""
    import json

    if not notebook.exists():
        return []
    return [c for c in json.loads(notebook.read_text())["cells"] if c["cell_type"] == "code"]


def _shows_progress(notebook: Path, cell: int) -> bool:
    """Whether code cell ``cell`` of the executed ``notebook`` displayed a tqdm progress bar."""
    from slides import is_progress_bar  # beside this script: the slides' rules recognise a bar the same way

    code = _code_cells(notebook)
    outputs = code[cell]["outputs"] if cell < len(code) else []
    return any(is_progress_bar(o) for o in outputs)


if __name__ == "__main__":
    sys.exit(main())
