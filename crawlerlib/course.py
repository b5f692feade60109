"""The course map, in one place: every act's notebook, key figure and one-line lesson.

The README's course map and the static site's home page are generated from it
(``scripts/site.py``).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Act:
    number: int
    title: str
    notebook: str
    figures: tuple
    lesson: str


ACTS = (
    Act(1, "Cold open", "01_cold_open", ("crawler_optimal.gif",), "four buttons, reward = Δx, and the best possible gait"),
    Act(2, "The setup", "02_setup", ("env_diagram.png", "state_reward_map.png"), "a robot becomes a finite MDP; where reward lives"),
    Act(3, "First contact", "03_first_contact", ("q_evolution.gif", "first_contact.png"),
        "Q-learning, learning curves, seeds, and a budget the study did not state"),
    Act(4, "The hyperparameter hunt", "04_hyperparameter_hunt", ("schedule_sweep.png", "optimum_scaling.png"),
        "sweeps done right: same seeds, seed-averaged optima, bootstrap intervals"),
    Act(5, "Bayesian optimization", "05_bayesian_optimization", ("bo_evolution.gif", "bo_7d.png"),
        "a GP surrogate and Expected Improvement; the winner's curse of noisy searches"),
    Act(6, "Population-based training", "06_population_based_training", ("pbt_lineage.png", "pbt_comparison.png"),
        "exploit and explore; what to copy; judging a search by many runs"),
    Act(7, "The schedule cliff", "07_schedule_cliff", ("gradient_sweep.png", "gradient_sweep_trajectory.png"),
        "a sharp transition in exploration, and an evolutionary band search"),
    Act(8, "Scaling laws", "08_scaling_laws", ("scaling_result.png",), "power law against saturation, with honest error bars"),
    Act(9, "The recipe twist", "09_recipe_twist", ("axis_sweep_alpha.png", "axis_sweep_gamma.png", "gamma_ceiling.png"),
        "what γ asks for, computed exactly: the γ = 0.95 plateau explained"),
    Act(10, "Function approximation", "10_function_approximation",
        ("compare_tabular_vs_dqn.png", "compare_reward_shaping.png", "smoothing_window_sweep.png"),
        "a NumPy DQN against tabular Q-learning; reward shaping"),
    Act(11, "The reckoning", "11_reckoning", ("optimal_policy.png",),
        "determinism, value iteration, Karp's ceiling v*, the 16-step limit cycle"),
    Act(12, "Closing the gap, or trying to", "12_exploration", ("compare_exploration.png",),
        "ε-greedy, count bonus, UCB1: more time helps only if exploration gets it too"),
    Act(13, "The model-based pivot", "13_model_based_pivot", ("rmax_frontier.png",),
        "Dyna and R-MAX; optimism as exploration; what a PAC bound promises"),
    Act(14, "The full arc", "14_full_arc", ("full_arc.png",),
        "every method at its budget; R-MAX's exact model; what R_max, n and κ do"),
    Act(15, "Synthesis", "15_synthesis", ("ladder.png",), "the ladder against v*, and every claim of the course in one table"),
)
