"""The exercises' checks can be trusted: for every exercise, the instructor edition's solution
passes, the student edition's stub fails with "not yet", and a typical mistake fails with its
diagnosis. The student edition holds no solution code.
"""

from __future__ import annotations

import re
from pathlib import Path

import jupytext
import numpy as np
import pytest
from helpers import NOTEBOOKS, load_script

from crawlerlib import physics
from crawlerlib.course import exercises

ROOT = Path(__file__).resolve().parents[1]
CHECK = re.compile(r'exercises\.check\("(A?[\d.]+)",\s*(\w+)\)')


def _student_module():
    return load_script("student")


def _exercise_cells():
    """{exercise id: (solution source, function name, earlier solutions of its notebook)} from the tagged cells.

    A later exercise may use an earlier one's function (9.2 uses 9.1's), as in the notebook."""
    found = {}
    for source in NOTEBOOKS:
        cells, earlier = jupytext.read(source).cells, []
        for k, cell in enumerate(cells):
            if "check" in cell.metadata.get("tags", []):
                exercise, name = CHECK.search(cell.source).groups()
                solution = next(c for c in reversed(cells[:k]) if "exercise" in c.metadata.get("tags", []))
                found[exercise] = (solution.source, name, "\n\n".join(earlier))
                earlier.append(solution.source)
    return found


CELLS = _exercise_cells()


def _function(source: str, name: str, earlier: str = ""):
    namespace = {"np": np, "physics": physics}
    exec(compile(earlier + "\n\n" + source, f"<exercise {name}>", "exec"), namespace)
    return namespace[name]


def test_every_registered_exercise_is_in_a_notebook_and_tagged():
    assert set(CELLS) == set(exercises.EXERCISES)
    for solution, _, _ in CELLS.values():
        assert "# BEGIN SOLUTION" in solution and "# END SOLUTION" in solution


@pytest.mark.parametrize("exercise", sorted(CELLS))
def test_the_solution_passes_and_the_stub_does_not(exercise, capsys):
    solution, name, earlier = CELLS[exercise]
    assert exercises.check(exercise, _function(solution, name, earlier)).passed
    assert capsys.readouterr().out.startswith("✓")
    stub = _function(_student_module().strip_solutions(solution), name, earlier)
    result = exercises.check(exercise, stub)
    assert not result.passed and "not yet" in result.message
    assert capsys.readouterr().out.startswith("✗")


def _wrong_displacement(theta0, phi0, theta1, phi1):  # forgets the lift-off case
    x0, y0 = physics.tip_position(theta0, phi0)
    x1, y1 = physics.tip_position(theta1, phi1)
    if y1 < 0 and y0 <= 0:
        return float(np.hypot(x0, y0) - np.hypot(x1, y1))
    if y1 < 0:
        return float(x0 - y0 * (x1 - x0) / (y1 - y0) - np.hypot(x1, y1))
    return 0.0


def _no_gamma(Q, s, a, r, s_next, alpha, gamma):
    Q[s, a] += alpha * (r + Q[s_next].max() - Q[s, a])
    return Q


def _lowest_index(q, epsilon):
    q = np.asarray(q, dtype=float)
    return epsilon / q.size + (1 - epsilon) * (np.arange(q.size) == np.argmax(q))


def _returns_q(T, R, gamma, tol):
    V = np.zeros(T.shape[0])
    for _ in range(10_000):
        V_new = (R + gamma * V[T]).max(axis=1)
        if np.abs(V_new - V).max() < tol:
            break
        V = V_new
    return R + gamma * V[T]


def _window_start(rewards, v_star):
    sums = np.convolve(rewards, np.ones(1000), mode="valid")
    hit = np.flatnonzero(sums / 1000 >= 0.85 * v_star)
    return int(hit[0]) if hit.size else None


def _one_lap(rewards, gamma):
    return float(np.sum(gamma ** np.arange(len(rewards)) * np.asarray(rewards, dtype=float)))


def _by_average(a, b, gamma):
    return "a" if np.mean(a) >= np.mean(b) else "b"


def _ucb_log10(q, n, t, c):
    untried = np.flatnonzero(n == 0)
    return int(untried[0]) if untried.size else int(np.argmax(q + c * np.sqrt(np.log10(t) / n)))


def _no_slip(T, R, V, s, a, p, gamma):
    return R[s, a] + gamma * V[T[s, a]]


def _score_without_normaliser(theta, phi_s, a):
    return np.outer(phi_s, np.eye(theta.shape[1])[a])


def _next_state_unclipped(s, d_arm, d_hand, n_arm, n_hand):
    i, j = divmod(s, n_hand)
    return int(np.rint(i + d_arm)) * n_hand + int(np.rint(j + d_hand))


def _bonus_over_n(r, n, beta, gamma, next_best):
    return r + beta / n + gamma * next_best


def _luckiest_run(decays, scores):
    return decays[int(np.argmax(np.asarray(scores).max(axis=1)))]


def _linear_fit(B, y):
    b, a = np.polyfit(np.log(B), np.log(y), 1)
    return float(b), float(np.exp(a))  # swapped


def _td_mean(rewards, q_next, gamma):
    return rewards + gamma * q_next.mean(axis=1)


def _optimism_once(known, r_hat, s_next, V, r_max, gamma):
    return r_hat + gamma * V[s_next] if known else r_max


def _index_not_count(rewards, distance):
    reached = np.flatnonzero(np.cumsum(rewards) >= distance)
    return int(reached[0]) if reached.size else None


def _no_sigma_term(mean, std, best):
    from scipy.stats import norm

    return (mean - best) * norm.cdf((mean - best) / std)


def _swapped_roles(scores, quantile):
    order = np.argsort(scores)[::-1]
    k = max(1, int(round(quantile * len(scores))))
    return order[:k].tolist(), order[-k:].tolist()


def _cliff_index(decays, velocity, threshold):
    above = np.flatnonzero(np.asarray(velocity) >= threshold)
    return int(above[0]) if above.size else None


def _upside_down(percents):
    return sorted(percents, key=percents.get)


def _arm_fastest(i, j, n_arm, n_hand):
    return j * n_arm + i


def _gamma_times(gamma, factor):
    return gamma * factor


def _saturation_swapped(B, t_inf, k):
    return t_inf * k / (B + k)


def _mse_grad(delta):
    return np.asarray(delta, dtype=float)


def _best_reward(T, R):
    return float(np.max(R))


def _dyna_wrong_state(Q, model_next, model_reward, s, a, alpha, gamma):
    Q[s, a] += alpha * (model_reward[s, a] + gamma * Q[s].max() - Q[s, a])
    return Q


def _median_dropping_never(values):
    kept = [v for v in values if v is not None]
    return float(np.median(kept)) if kept else None


def _full_window_of_gait(explore_steps):
    return explore_steps + 1000


MISTAKES = {
    "1.1": (_index_not_count, "off by one"),
    "2.1": (_wrong_displacement, "lifting off"),
    "2.2": (_arm_fastest, "the hand fastest"),
    "6.2": (_gamma_times, "past 1"),
    "8.2": (_saturation_swapped, "swapped"),
    "10.2": (_mse_grad, "squared error"),
    "11.2": (_best_reward, "best single reward"),
    "13.2": (_dyna_wrong_state, "model's"),
    "14.2": (_median_dropping_never, "dropped the runs"),
    "5.1": (_no_sigma_term, "σ·φ(z) term is missing"),
    "6.1": (_swapped_roles, "swapped"),
    "7.1": (_cliff_index, "you returned the index"),
    "15.1": (_upside_down, "upside down"),
    "3.1": (_no_gamma, "γ is missing"),
    "3.2": (_lowest_index, "ties must share"),
    "4.1": (_luckiest_run, "single best run"),
    "8.1": (_linear_fit, "swapped"),
    "9.1": (_one_lap, "you summed one lap"),
    "10.1": (_td_mean, "takes the max"),
    "13.1": (_optimism_once, "forever"),
    "9.2": (_by_average, "average reward per step"),
    "11.1": (_returns_q, "you returned Q"),
    "12.1": (_ucb_log10, "natural log"),
    "12.2": (_bonus_over_n, "not β/N"),
    "A1.1": (_no_slip, "you left out the slip"),
    "A2.1": (_score_without_normaliser, "−π part is missing"),
    "A3.1": (_next_state_unclipped, "clip each angle"),
    "14.1": (_window_start, "where the window *starts*"),
    "16.1": (_full_window_of_gait, "85 % of it is enough"),
}


@pytest.mark.parametrize("exercise", sorted(MISTAKES))
def test_a_typical_mistake_is_named(exercise):
    answer, diagnosis = MISTAKES[exercise]
    result = exercises.check(exercise, answer)
    assert not result.passed and diagnosis in result.message, result.message


def test_expected_improvement_written_with_scipy_stats_passes():
    """The check computes Φ and φ from their formulas; an answer written with scipy.stats.norm is as right."""
    from scipy.stats import norm

    def with_scipy_stats(mean, std, best):
        z = (mean - best) / std
        return (mean - best) * norm.cdf(z) + std * norm.pdf(z)

    result = exercises.check("5.1", with_scipy_stats)
    assert result.passed, result.message


@pytest.mark.parametrize("answer", [None, 3, "text", lambda *a: 1 / 0])
def test_a_check_reports_and_never_raises(answer):
    for exercise in exercises.EXERCISES:
        result = exercises.check(exercise, answer)
        assert not result.passed and result.message.startswith("✗")


def test_hints_are_there_on_request_and_unknown_ids_are_refused(capsys):
    for exercise in exercises.EXERCISES:
        assert exercises.hint(exercise).startswith(f"Hint for exercise {exercise}")
    with pytest.raises(ValueError, match="exercise="):
        exercises.check("99.9", None)


def test_the_student_edition_holds_no_solution_and_no_instructor_cell(tmp_path):
    student = _student_module()
    texts = []  # each notebook converted once: the edition is a pure function of its source
    for source in NOTEBOOKS:
        notebook = student.student_notebook(source)
        text = "\n".join(cell.source for cell in notebook.cells)
        assert "BEGIN SOLUTION" not in text and "END SOLUTION" not in text
        assert not any("instructor" in cell.metadata.get("tags", []) for cell in notebook.cells)
        texts.append(text)
    assert len(texts) >= 18
    for solution, _, _ in CELLS.values():
        body = re.search(r"# BEGIN SOLUTION\n(.*?)# END SOLUTION", solution, re.S).group(1)
        for line in (line.strip() for line in body.splitlines()):
            if len(line) > 25:  # a distinctive solution line must not survive anywhere
                assert all(line not in text for text in texts), line


def test_the_student_run_executes_whole_notebooks_exactly_where_an_exercise_is_used_later():
    import nbformat

    student = _student_module()

    def notebook(*cells):
        nb = nbformat.v4.new_notebook()
        for source, tags in cells:
            cell = nbformat.v4.new_code_cell(source)
            cell.metadata["tags"] = tags
            nb.cells.append(cell)
        return nb

    setup = ("import numpy as np", [])
    exercise = ("def my_step(x):\n    ...", ["exercise"])
    check = ('exercises.check("3.1", my_step)', ["check"])
    heavy = ("train_for_an_hour()", [])
    reduced, whole = student.runnable(notebook(setup, exercise, check, heavy))
    assert not whole and [c.source for c in reduced.cells] == [setup[0], exercise[0], check[0]]
    _, whole = student.runnable(notebook(setup, exercise, check, ("loop(my_step)", [])))
    assert whole
    wholes = {p.stem for p in NOTEBOOKS if student.runnable(student.student_notebook(p))[1]}
    assert {"03_first_contact", "11_reckoning"} <= wholes
