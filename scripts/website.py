"""Build the static site of the course, and regenerate the README's generated sections.

    python scripts/website.py build    # build/site/ from the executed notebooks in build/executed/
    python scripts/website.py readme   # rewrite README.md's course map and results, and INSTRUCTORS.md
    python scripts/website.py check    # fail if README.md's generated sections or INSTRUCTORS.md are stale

The site is a Jupyter Book (Sphinx): a home page with the course map, one page per act (the
executed notebook, with its figures and claim tables), and a page with every claim of the course.
It builds with no network: no execution, no remote inventories, MathJax served from the site
itself (sphinx-mathjax-offline), and widgets shown as their static snapshots. Its configuration
is ``website/_config.yml``, with a Sphinx extension of its own in ``website/_ext/``.

Two settings matter for what a reader sees. Widget views are removed from the render priority
(``None``), so each widget's display falls back to the snapshot it carries (``text/html``: the
figure and a note that it is live in Jupyter). Markdown displayed by code cells (the claim tables,
computed prose) is parsed as MyST, so its tables and ``$…$`` math render as on the notebook's own
markdown cells.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

from common import ROOT, Command, main, notebook_jobs

from crawlerlib import paths, stats
from crawlerlib.course import ACT_NUMBERS, ACTS, claims, exercises

CONFIGURATION = ROOT / "website"
EXECUTED = ROOT / "build" / "executed"
SOURCE = ROOT / "build" / "site-src"
OUT = ROOT / "build" / "site"

GUIDE_INTRO = """\
Each act is a 50-minute session. Before class, open the act (double-click the `.py` in JupyterLab) and
run **Kernel → Restart Kernel and Run All Cells**; then present it as slides with **Alt+R** (RISE:
the title and each section open a slide; set-up and assertion cells are skipped). Re-run any cell
live with Ctrl+Enter. A typical session: 5 minutes on the last act's recap, 30 on the sections
below (running the live cells as you go), 10 on the discussion question, 5 on the exercise.

The widgets are live in the slides too: run a widget's cell from its slide (Ctrl+Enter) and its
controls appear there, driven by the notebook's kernel. This needs the ipywidgets 8.1.2 pair the
project pins; later JupyterLab widget managers do not load in RISE's slide app.
"""


CHALLENGE_GUIDE = """\
## Running the challenge in class

Act 16 introduces the challenge; this is how to run one with a class. The public split is for practice,
the held-out split for grading: its seeds come from a secret only you know, and it adds CS188's 9 × 13
crawler and A1's slippery floor, so an agent tuned to the public seeds gains nothing there.

1. **Before class, choose a secret** and keep it in the environment only, never on a slide, in a file
   under version control, or on a command line (other users can read command lines):
   `export CRAWLER_CHALLENGE_SECRET="$(python -c 'import secrets; print(secrets.token_urlsafe(16))')"`.
   Write it down somewhere safe: the same secret regrades the same split.
2. **Students practise on the public split.** `crawler challenge example > my_agent.py` gives them the
   example agent (ε-greedy Q-learning); `crawler challenge run my_agent.py` grades it (the example takes a
   few seconds on two cores) and prints its medians, intervals, score and any failed run with its reason.
   The protocol is on act 16's page: one file, `make_agent`, `act`, `observe`, optionally `greedy`.
3. **Collect one file per student**, named as it should appear on the board, and grade them on the
   held-out split into one board: `for f in submissions/*.py; do crawler challenge run "$f" --split heldout
   --board class.jsonl; done`, then `crawler challenge baselines --split heldout --board class.jsonl` for the
   course's rows. Several graders (two TAs, two terminals) may append to the same board at once on a local
   disk (the appends are locked with `flock`, which network file systems may not honour).
4. **Show the board**: `crawler challenge board --board class.jsonl` (or `--markdown` for a slide). Each
   split is ranked apart; the score is the weakest variant's upper end of the median t85's 90 % interval,
   so one lucky seed does not win. The split's name carries a commitment (a hash of the secret): rows graded
   with the same secret share it.
5. **After class**, publishing the secret lets anyone check the grading (its hash is the commitment in the
   split's name); a new class needs a new secret.

Each run has its own process and limits (`--wall-seconds`, `--cpu-seconds`, `--memory-mb`, `--step-seconds`,
`--startup-seconds`), and an agent that crashes, hangs, prints too much or returns an invalid action gets a
failed row with the reason while the others are graded. **The harness is not a security sandbox**: a
student's file runs with your rights. Read the files first, or grade in a throwaway container or virtual
machine. For a large class, point the same command at a dask cluster: `--scheduler tcp://host:8786`.
"""


def _live_cells(act, timings):
    """(section, first line, seconds) of each code cell the slides show, in order."""
    import jupytext

    cells = jupytext.read(ROOT / "notebooks" / f"{act.notebook}.py").cells
    section, code_index, out = act.title, 0, []
    for cell in cells:
        if cell.cell_type == "markdown" and cell.source.lstrip().startswith("## "):
            section = cell.source.lstrip()[3:].splitlines()[0].strip()
        if cell.cell_type != "code":
            continue
        kind = cell.metadata.get("slideshow", {}).get("slide_type")
        seconds = timings[code_index]["seconds"] if timings and code_index < len(timings) else None
        code_index += 1
        if kind != "skip":
            first = next((line for line in cell.source.splitlines() if line.strip() and not line.startswith("#")), "")
            out.append((section, first.strip()[:70], seconds))
    return out


def _how_to_run(seconds) -> str:
    if seconds is None:
        return ""
    if seconds <= 2:
        return "live"
    if seconds <= 5:
        return "live (progress bar)"
    return "show the Run All result; re-run only if time allows"


def instructors_guide(with_timings: bool) -> str:
    """The instructor's guide, from the course registry; with measured cell times from the last run."""
    import json

    path = EXECUTED / "cell_timings.json"
    timings = json.loads(path.read_text()) if with_timings and path.exists() else {}
    lines = ["# The instructor's guide", "", GUIDE_INTRO]
    if with_timings:
        jobs = notebook_jobs(EXECUTED)
        shared = f", with {jobs} notebooks running side by side (so slower than in class)" if jobs > 1 else ""
        lines += [f"Times are those the build measured on its machine (2 cores) for each cell, in this build{shared}.", ""]
    else:
        lines += ["The cell times are on the course site's copy of this guide, measured by each build "
                  "(`bash scripts/build.sh`), and printed by `bash scripts/bench.sh`.", ""]
    for act in ACTS:
        lines += [f"## {act.label} · {act.title}", "", f"*{act.lesson}.* Notebook `notebooks/{act.notebook}.py`.", ""]
        cells = _live_cells(act, timings.get(act.notebook))
        if with_timings:
            total = sum(t for _, _, t in cells if t is not None)
            lines += [f"**Live cells** ({len(cells)}, {total:.1f} s of computing in all):", "",
                      "| section | cell | measured | how to run it |", "| --- | --- | ---: | --- |"]
            lines += [f"| {sec} | `{first}` | {'' if t is None else f'{t:.1f} s'} | {_how_to_run(t)} |" for sec, first, t in cells]
        else:
            lines += [f"**Live cells** ({len(cells)}):", "", "| section | cell |", "| --- | --- |"]
            lines += [f"| {sec} | `{first}` |" for sec, first, _ in cells]
        lines.append("")
        for moment in act.widgets:
            lines += [f"**Widget moment: {moment.widget}.** Ask first: *{moment.predict}* Then move the controls. "
                      f"What the room should see: {moment.observe}", ""]
        lines += [f"**Discussion.** {act.discussion}", "", f"**Assign.** {act.exercise}", ""]
    lines += [CHALLENGE_GUIDE]
    return "\n".join(lines).rstrip() + "\n"


def course_map(link) -> str:
    rows = ["| act | notebook | key figure | lesson |", "| --- | --- | --- | --- |"]
    for act in ACTS:
        figure = act.figures[-1]
        rows.append(f"| {act.number} {act.title} | [{act.notebook}]({link(act)}) | ![{figure}](figures/{figure}) | {act.lesson} |")
    return "\n".join(rows)


def favicon(path: Path) -> None:
    """A 32 × 32 icon of the crawler (body, arm, hand), drawn here rather than shipped as a binary."""
    from PIL import Image, ImageDraw

    icon = Image.new("RGBA", (32, 32), (0, 0, 0, 0))
    pen = ImageDraw.Draw(icon)
    pen.rectangle((2, 16, 16, 28), fill=(31, 119, 180, 255))
    pen.line((16, 18, 25, 9), fill=(214, 39, 40, 255), width=3)
    pen.line((25, 9, 30, 27), fill=(44, 160, 44, 255), width=3)
    icon.save(path)


def build() -> None:
    missing = [a.notebook for a in ACTS if not (EXECUTED / f"{a.notebook}.ipynb").exists()]
    if missing:
        sys.exit(f"site: executed notebooks missing in {EXECUTED}: {', '.join(missing)} (run scripts/build.sh)")
    shutil.rmtree(SOURCE, ignore_errors=True)
    SOURCE.mkdir(parents=True)
    shutil.copy(CONFIGURATION / "_config.yml", SOURCE / "_config.yml")
    shutil.copytree(ROOT / "figures", SOURCE / "figures")
    favicon(SOURCE / "favicon.png")
    shutil.copytree(CONFIGURATION / "_ext", SOURCE / "_ext", ignore=shutil.ignore_patterns("__pycache__"))
    for act in ACTS:
        shutil.copy(EXECUTED / f"{act.notebook}.ipynb", SOURCE / f"{act.notebook}.ipynb")
    home = ["# Teaching a Robot Arm to Crawl", "",
            f"A literate course in reinforcement learning on the CS188 crawler, in {_acts_and_appendices()}. "
            "Every claim of the study it "
            "follows is re-run as an experiment: each act shows the reported number beside the measured one, and a verdict.",
            "", "![The optimal gait](figures/crawler_optimal.gif)", "", "## The course map", "",
            course_map(lambda act: f"{act.notebook}.ipynb"), "",
            f"The [table of every claim](claims.md) gathers the verdicts of all {_acts_and_appendices()}; the "
            "[instructor's guide](instructors.md) plans a 50-minute session for each, and the [challenge's "
            "leaderboard](challenge.md) ranks agents graded against v*. The widgets are live when the "
            "notebooks run in Jupyter; here they appear as static snapshots."]
    (SOURCE / "index.md").write_text("\n".join(home) + "\n")
    (SOURCE / "instructors.md").write_text(instructors_guide(with_timings=True))
    (SOURCE / "challenge.md").write_text(challenge_page())
    (SOURCE / "claims.md").write_text(
        "# Every claim of the course\n\nRebuilt from the notebooks' claim checks (`build/claims/registry.json`) each time "
        "the course is built.\n\n## The verdict rule\n\nEvery row states its criterion: the band of values that agree "
        f"with the claim. The measurement comes with its uncertainty (a {stats.CONFIDENCE * 100:g} % bootstrap interval over "
        "seeds, or an exact number), and one rule, computed by `crawlerlib.course.claims` for every row of the course, "
        "turns the two into a verdict:\n\n" + claims.vocabulary_table() + "\n\n" + claims.RULE + " Each notebook "
        "asserts its verdicts, so CI fails when one changes.\n\n## The claims\n\n"
        + claims.registry_table() + "\n")
    toc = (["format: jb-book", "root: index", "chapters:"] + [f"- file: {a.notebook}" for a in ACTS]
           + ["- file: claims", "- file: challenge", "- file: instructors"])
    (SOURCE / "_toc.yml").write_text("\n".join(toc) + "\n")
    shutil.rmtree(OUT, ignore_errors=True)
    subprocess.run([str(Path(sys.executable).with_name("jupyter-book")), "build", str(SOURCE), "--path-output", str(OUT), "--quiet"],
                   check=True)
    print(f"site: {OUT / '_build' / 'html' / 'index.html'}")


def _acts_and_appendices() -> str:
    appendices = len(ACTS) - len(ACT_NUMBERS)
    return f"{len(ACT_NUMBERS)} acts and {appendices} " + ("appendix" if appendices == 1 else "appendices")


def challenge_page() -> str:
    """The leaderboard page: the rows this build's code graded (act 16 adds the course's own)."""
    from crawlerlib.challenge import leaderboard

    rows, _ = leaderboard.read()
    version = leaderboard.course_version()
    current = [r for r in rows if r["course_version"] == version]
    older = len({(r["name"], r["sha256"], r["split"]) for r in rows if r["course_version"] != version})
    note = (f"\n\n{older} agent(s) graded by earlier versions of the course are left out: their scores belong to "
            "that code." if older else "")
    return ("# The challenge's leaderboard\n\nAgents graded against v* by `crawler challenge run` (act 16 explains the "
            "protocol, the scores and how to enter). Each split is ranked apart, by the upper end of the median t85's "
            "90 % interval on the agent's weakest variant; rows with a failed run come last, unranked. This page shows "
            f"the board of the build (`build/challenge/leaderboard.jsonl`), course version `{version}`.{note}\n\n"
            + leaderboard.markdown(current) + "\n")


def exercise_count() -> str:
    """The README's sentence on how many exercises each act has, counted from the exercises' registry."""
    per_act = Counter(id.rsplit(".", 1)[0] for id in exercises.EXERCISES)
    by_count = {}
    for act, n in per_act.items():
        by_count.setdefault(n, []).append(act)
    parts = [f"{n} in {'act' if len(acts) == 1 else 'acts'} {', '.join(acts)}" for n, acts in sorted(by_count.items(), reverse=True)]
    return (f"Exercises end every act and appendix: {len(exercises.EXERCISES)} in all ({'; '.join(parts)}; A1–A3 are the "
            "appendices).")


def readme_text() -> str:
    """README.md with its generated sections (course map, results) rendered from the course and the registry."""
    text = (ROOT / "README.md").read_text()
    counts = claims.verdict_counts()
    rows = claims.all_claims()
    results = [f"{len(rows)} claims, re-measured by the notebooks and judged by one verdict rule (`crawlerlib.course.claims`; "
               "the site's claims page defines each verdict): "
               + ", ".join(f"**{n} {verdict}**" for verdict, n in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))) + ".",
               "", "| act | claim | reported | measured | verdict | margin |", "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:  # the margin: how far the part nearest its band's edge lies from it, in widths of its interval
        margin = claims.margin_text(r).removeprefix("margin ").removeprefix("margin: ")
        results.append(f"| {r['act']} | {r['claim_id']} {r['claim']} | {r['reported']} | {r['measured']} | {r['verdict']} | "
                       f"{margin or '—'} |")
    results.append("")
    results.append("This section is generated by `python scripts/website.py readme` from `build/claims/registry.json`; "
                   "the site's claims page is built from the same file, and the test command fails when this "
                   "section differs from what the run's registry renders.")
    for marker, body in (("course-map", course_map(lambda act: f"notebooks/{act.notebook}.py")), ("exercises", exercise_count()),
                         ("results", "\n".join(results))):
        start, end = f"<!-- {marker}:start -->", f"<!-- {marker}:end -->"
        head, rest = text.split(start)
        _, tail = rest.split(end)
        text = f"{head}{start}\n{body}\n{end}{tail}"
    return text


GENERATED = {"README.md": readme_text, "INSTRUCTORS.md": lambda: instructors_guide(with_timings=False)}


def readme() -> None:
    for name, render in GENERATED.items():
        (ROOT / name).write_text(render())
        print(f"{name}: regenerated")


def check() -> None:
    """Exit non-zero if a committed generated file differs from what this run renders."""
    import difflib

    problems = claims.audit_registry()
    if problems:  # the rule's every deciding part clears the margin; every row reads the study's words
        sys.exit("site: the registry breaks the verdict rule:\n  " + "\n  ".join(problems))
    stale = []
    for name, render in GENERATED.items():
        committed, fresh = (ROOT / name).read_text(), render()
        if committed != fresh:
            stale.append(name)
            diff = difflib.unified_diff(committed.splitlines(), fresh.splitlines(), f"{name} (committed)", f"{name} (this run)",
                                        lineterm="", n=0)
            print("\n".join(list(diff)[:40]))
    if stale:
        platform = paths.results_dir("executed") / "platform.json"
        if platform.exists():
            import machine  # beside this script

            print("\nthe machine this run computed its results on (build/executed/platform.json):")
            print("\n".join(machine.record_lines(json.loads(platform.read_text()))))
        sys.exit(f"site: {', '.join(stale)} differ from what this run renders: run `python scripts/website.py readme` "
                 "(or `bash scripts/build.sh`) and commit the result")
    print("site: README.md and INSTRUCTORS.md match this run")


COMMANDS = {
    "build": Command(lambda args: build(), "build the static site (build/site/) from build/executed/"),
    "readme": Command(lambda args: readme(), "regenerate README.md's generated sections and INSTRUCTORS.md"),
    "check": Command(lambda args: check(), "fail if README.md or INSTRUCTORS.md differ from what this run renders"),
}

if __name__ == "__main__":
    sys.exit(main(__doc__, COMMANDS))
