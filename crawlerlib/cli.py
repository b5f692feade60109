"""The ``crawler`` command line: ``crawler solve`` prints the dynamic-programming facts."""

from __future__ import annotations

import argparse
import sys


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


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="crawler", description="The CS188 crawler, solved and learned.")
    sub = parser.add_subparsers(dest="command", required=True)
    solve = sub.add_parser("solve", help="print v*, the optimal limit cycle and the steps to a distance")
    solve.add_argument("--n-arm", type=int, default=36, help="arm buckets (default 36)")
    solve.add_argument("--n-hand", type=int, default=52, help="hand buckets (default 52)")
    solve.add_argument("--gamma", type=float, default=0.99, help="discount for value iteration (default 0.99)")
    solve.add_argument("--distance", type=float, default=500.0, help="distance to reach (default 500)")
    solve.set_defaults(run=_solve)
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except ValueError as error:
        print(f"crawler: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
