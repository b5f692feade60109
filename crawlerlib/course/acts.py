"""The course map, in one place: every act's notebook, key figure and one-line lesson, and what an
instructor needs to teach it (the widget moments with their predict-then-observe questions, a
discussion question, the exercise to assign).

The README's course map, the static site's home page and the instructor's guide (the site's
page and ``INSTRUCTORS.md``) are generated from it (``scripts/website.py``); so are the lists of
notebooks the build executes and the student edition strips.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class WidgetMoment:
    """A widget in class: the question the room answers *before* the instructor moves a control."""

    widget: str
    predict: str
    observe: str


@dataclass(frozen=True)
class Act:
    number: int | str  # 1 … 15 for the acts, "A1" … for the appendices
    title: str
    notebook: str
    figures: tuple
    lesson: str
    discussion: str = ""
    then: str = ""  # what to assign after the act's checked exercises (an open question, a 'Try it')
    widgets: tuple = ()

    @property
    def label(self) -> str:
        """"Act 3" or "Appendix A1"."""
        return f"Act {self.number}" if isinstance(self.number, int) else f"Appendix {self.number}"

    @property
    def is_appendix(self) -> bool:
        return not isinstance(self.number, int)

    @property
    def exercise(self) -> str:
        """The exercise to assign: the act's checked exercises (from :mod:`crawlerlib.course.exercises`), then :attr:`then`."""
        from . import exercises

        checked = exercises.of_act(self.number)
        if not checked:
            return self.then[:1].upper() + self.then[1:]
        ids = " and ".join(e.id for e in checked)
        titles = ", and ".join(e.title for e in checked)
        return f"Exercise{'s' if len(checked) > 1 else ''} {ids} (checked): {titles}; then {self.then}"


ACTS = (
    Act(1, "Cold open", "01_cold_open", ("crawler_optimal.gif",), "four buttons, reward = Δx, and the best possible gait",
        discussion="The reward is only 'how far did I move'. What would you expect a learner to find first: "
                   "a good gait, or a way to wiggle without moving?",
        then="the act's 'Try it', a gait faster than 0.5 units per step."),
    Act(2, "The setup", "02_setup", ("env_diagram.png", "state_reward_map.png"), "a robot becomes a finite MDP; where reward lives",
        discussion="Almost every state pays nothing for its best single move. Why does that make exploration, "
                   "not learning, the hard part of this problem?",
        then="the act's open question, the reward map at CS188's 9 × 13 resolution.",
        widgets=(WidgetMoment("Be the crawler", "Which button, pressed with the hand on the ground, drags the body "
                              "forward? Which one in the air does nothing?",
                              "Δx is positive only while the tip pushes on the ground; in the air every move pays 0."),)),
    Act(3, "First contact", "03_first_contact", ("q_evolution.gif", "first_contact.png"),
        "Q-learning, learning curves, seeds, and a budget the study did not state",
        discussion="Ten seeds of the same recipe: most crawl at one speed, some never start. Which number would you "
                   "report, and what does a single run tell you?",
        then="the open question, an ε decay that crawls within 30,000 steps.",
        widgets=(WidgetMoment("ε/τ explorer", "As τ → 0, what happens to the softmax policy's entropy? And at "
                              "τ = 100?", "τ → 0 is greedy (entropy 0); a large τ is uniform (entropy 1). ε-greedy "
                              "never goes below ε/n per action."),)),
    Act(4, "The hyperparameter hunt", "04_hyperparameter_hunt", ("schedule_sweep.png", "optimum_scaling.png"),
        "sweeps done right: same seeds, seed-averaged optima, bootstrap intervals",
        discussion="The best configuration of one noisy sweep is partly the luckiest. How does resampling seeds "
                   "tell you how sure you are of an optimum?",
        then="the optimum by max_v instead of mean_v, and which objective to report."),
    Act(5, "Bayesian optimization", "05_bayesian_optimization", ("bo_evolution.gif", "bo_7d.png"),
        "a GP surrogate and Expected Improvement; the winner's curse of noisy searches",
        discussion="Each evaluation averages 3 seeds. Why does the best of 60 such evaluations overstate its own "
                   "score, and how big is the effect here?",
        then="re-run the 2-D search with another seed of the search itself: does it find the same region?"),
    Act(6, "Population-based training", "06_population_based_training", ("pbt_lineage.png", "pbt_comparison.png"),
        "exploit and explore; what to copy; judging a search by many runs",
        discussion="Copying a winner's Q-table into a loser's body: meaningful or not, on this MDP? What makes a "
                   "Q-table transferable between members?",
        then="one PBT variant with 8 members instead of 16: does the lottery get worse?"),
    Act(7, "The schedule cliff", "07_schedule_cliff", ("gradient_sweep.png", "gradient_sweep_trajectory.png"),
        "a sharp transition in exploration, and an evolutionary band search",
        discussion="A cliff in a hyperparameter: what does it say about the problem, and what about the budget?",
        then="at a 100k budget with the schedule explorer.",
        widgets=(WidgetMoment("Schedule explorer", "At a 50,000-step budget, which ε decay crawls: 20,000 steps or "
                              "60,000? And if the budget doubles?", "Read it off the curves, then off the gradient "
                              "sweep above: the agents either never start or crawl, with little in between."),)),
    Act(8, "Scaling laws", "08_scaling_laws", ("scaling_result.png",), "power law against saturation, with honest error bars",
        discussion="Five budgets and a confidence interval on an exponent: when is a fitted law evidence, and when is "
                   "it a curve through noise?",
        then="fit the first four budgets only and compare its prediction for 250k with the data."),
    Act(9, "The recipe twist", "09_recipe_twist", ("axis_sweep_alpha.png", "axis_sweep_gamma.png", "gamma_ceiling.png"),
        "what γ asks for, computed exactly: the γ = 0.95 plateau explained",
        discussion="With γ = 0.95 the optimal policy of the objective is not the fastest gait. Is the plateau of acts "
                   "3–8 a failure of learning or of the objective?",
        then="the γ-optimal policy's velocity at γ = 0.97 and 0.98."),
    Act(10, "Function approximation", "10_function_approximation",
        ("compare_tabular_vs_dqn.png", "compare_reward_shaping.png", "smoothing_window_sweep.png"),
        "a DQN (NumPy, and jitted) against tabular Q-learning; reward shaping",
        discussion="The DQN replays each transition many times; tabular Q-learning uses it once. What would you have "
                   "to control for before crediting the DQN's win to generalisation?",
        then="the DQN on one-hot features."),
    Act(11, "The reckoning", "11_reckoning", ("optimal_policy.png",),
        "determinism, value iteration, Karp's ceiling v*, the 16-step limit cycle",
        discussion="Value iteration needs the tables; the probe shows they can be learned exactly from a random walk. "
                   "What then is left for model-free learning to be good at here?",
        then="value iteration at γ = 0.9, and Karp's ceiling at 9 × 13."),
    Act(12, "Closing the gap, or trying to", "12_exploration", ("compare_exploration.png",),
        "ε-greedy, count bonus, UCB1: more time helps only if exploration gets it too",
        discussion="Ten times the budget with the same ε decay does nothing; with the decay scaled it nearly reaches "
                   "v*. What does that say about 'more time does not help'?",
        then="UCB1 with c = 0.1 and c = 0.01 on the crawler.",
        widgets=(WidgetMoment("Bandit explorer", "Which strategy has the lowest regret after 1,000 pulls? What happens "
                              "to UCB's regret as c → 0?", "UCB and Thompson grow logarithmically; ε-greedy linearly; "
                              "with c → 0 UCB turns greedy and can lock onto a bad arm."),)),
    Act(13, "The model-based pivot", "13_model_based_pivot", ("rmax_frontier.png",),
        "Dyna and R-MAX; optimism as exploration; what a PAC bound promises",
        discussion="R-MAX's bound holds for R_max at the largest reward; the course's R-MAX uses a smaller one. "
                   "What does the guarantee then still promise?",
        then="R-MAX with optimistic_reward = 3."),
    Act(14, "The full arc", "14_full_arc", ("full_arc.png",),
        "every method at its budget; R-MAX's exact model; what R_max, n and κ do",
        discussion="Dyna-Q is bimodal over seeds. Which summary of ten runs would mislead, and which would not?",
        then="prioritized sweeping's threshold θ."),
    Act(15, "Synthesis", "15_synthesis", ("ladder.png",), "the ladder against v*, and every claim of the course in one table",
        discussion="Which of the study's claims did the course overturn, and which experiment would you run next?",
        then="pick one claim marked 'does not hold' and design the control that would settle it."),
    Act(16, "The class challenge", "16_challenge", ("challenge_t85.png",),
        "an agent file graded against v*: the protocol, the scores, the baselines, and an agent that beats the study",
        discussion="The reference agent is told the grid and what each move does. Is that fair play or a loophole? "
                   "Which of the study's agents could have used the same knowledge, and what would it have saved?",
        then="the challenge itself: copy the example agent, beat the baselines on the public split, and enter the "
             "held-out grading."),
    Act("A1", "A slippery floor", "A1_slippery_floor", ("slip_gain.png", "slip_learners.png"),
        "moves that slip: planning in expectation, the optimal gain, and learners whose models assume determinism",
        discussion="R-MAX with m = 1 was the best agent of the course on a firm floor and is among the worst on a "
                   "slippery one. What assumption broke, and what does m > 1 cost?",
        then="the open question, R-MAX with m = 3 and a longer budget."),
    Act("A2", "Policy gradients", "A2_policy_gradients", ("pg_crawler.png", "gym_learners.png"),
        "REINFORCE and PPO on the crawler and on Acrobot and MountainCar, beside Q-learning",
        discussion="A policy gradient follows the reward it has seen. What must happen before it has anything to "
                   "follow, and which of the course's learners make that happen on purpose?",
        then="the open question, which change lets REINFORCE learn Acrobot."),
    Act("A3", "Learned world models", "A3_world_models", ("world_model_error.png", "world_model_learning.png"),
        "an MLP dynamics model: its errors as data grows, planning on it, and the loop against R-MAX and the DQN",
        discussion="Planning on the learned model offline fails; in the loop it works. What does the loop add that "
                   "more data alone does not?",
        then="the open question, a better model against R-MAX's optimism."),
)


#: the numbers of the acts, in order (the appendices are not numbered)
ACT_NUMBERS = tuple(act.number for act in ACTS if not act.is_appendix)
#: the notebooks of the course, acts then appendices
NOTEBOOKS = tuple(act.notebook for act in ACTS)
