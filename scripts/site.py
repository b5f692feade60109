"""Build the static site of the course, and regenerate the README's generated sections.

    python scripts/site.py build    # build/site/ from the executed notebooks in build/executed/
    python scripts/site.py readme   # rewrite README.md's course map and results from the course and the registry

The site is a Jupyter Book (Sphinx): a home page with the course map, one page per act (the
executed notebook, with its figures and claim tables), and a page with every claim of the course.
It builds with no network: no execution, no remote inventories, MathJax served from the site
itself (sphinx-mathjax-offline), and widgets shown as their static snapshots.

Two settings matter for what a reader sees. Widget views are removed from the render priority
(``None``), so each widget's display falls back to the snapshot it carries (``text/html``: the
figure and a note that it is live in Jupyter). Markdown displayed by code cells (the claim tables,
computed prose) is parsed as MyST, so its tables and ``$…$`` math render as on the notebook's own
markdown cells.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from crawlerlib import claims  # noqa: E402
from crawlerlib.course import ACTS  # noqa: E402

EXECUTED = ROOT / "build" / "executed"
SOURCE = ROOT / "build" / "site-src"
OUT = ROOT / "build" / "site"

CONFIG = """\
title: Teaching a Robot Arm to Crawl
author: the crawlerlib course
logo: ""
only_build_toc_files: true
execute:
  execute_notebooks: "off"
html:
  favicon: favicon.png
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_multitoc_numbering: false
  extra_footer: "Every number on these pages was computed by the notebook it appears in."
launch_buttons:
  notebook_interface: ""
  binderhub_url: ""
  colab_url: ""
  thebe: false
sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
  local_extensions:
    course_site: _ext
  config:
    intersphinx_mapping: {}
    nb_ipywidgets_js: {}
    nb_mime_priority_overrides:
      - ["html", "application/vnd.jupyter.widget-view+json", null]
      - ["html", "application/vnd.jupyter.widget-state+json", null]
    nb_render_markdown_format: myst
    html_show_copyright: false
    html_context:
      default_mode: light
    html_theme_options:
      navigation_with_keys: true
      use_download_button: false
      use_fullscreen_button: false
"""


def course_map(link) -> str:
    rows = ["| act | notebook | key figure | lesson |", "| --- | --- | --- | --- |"]
    for act in ACTS:
        figure = act.figures[-1]
        rows.append(f"| {act.number} {act.title} | [{act.notebook}]({link(act)}) | ![{figure}](figures/{figure}) | {act.lesson} |")
    return "\n".join(rows)


# A Sphinx extension of the site's own. sphinx-thebe adds its inline configuration script after the
# HTML builder has started, so Sphinx lists it twice on every page and the browser reports
# "Identifier 'THEBE_JS_URL' has already been declared". Each page keeps one copy of each script.
SITE_EXTENSION = '''\
def _unique_scripts(app, pagename, templatename, context, doctree):
    seen, scripts = set(), []
    for script in context.get("script_files", []):
        # the copies differ only in an empty filename: None once, "" the other time
        key = (getattr(script, "filename", None) or "", repr(sorted(getattr(script, "attributes", {}).items())))
        if key not in seen:
            seen.add(key)
            scripts.append(script)
    # in place: the list is the builder's, and later handlers (MathJax) still add to it
    context["script_files"][:] = scripts


def setup(app):
    app.connect("html-page-context", _unique_scripts, priority=100)  # before any handler that returns a template
    return {"parallel_read_safe": True, "parallel_write_safe": True}
'''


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
    (SOURCE / "_config.yml").write_text(CONFIG)
    shutil.copytree(ROOT / "figures", SOURCE / "figures")
    favicon(SOURCE / "favicon.png")
    (SOURCE / "_ext").mkdir()
    (SOURCE / "_ext" / "course_site.py").write_text(SITE_EXTENSION)
    for act in ACTS:
        shutil.copy(EXECUTED / f"{act.notebook}.ipynb", SOURCE / f"{act.notebook}.ipynb")
    home = ["# Teaching a Robot Arm to Crawl", "",
            "A literate course in reinforcement learning on the CS188 crawler, in fifteen acts. Every claim of the study it "
            "follows is re-run as an experiment: each act shows the reported number beside the measured one, and a verdict.",
            "", "![The optimal gait](figures/crawler_optimal.gif)", "", "## The course map", "",
            course_map(lambda act: f"{act.notebook}.ipynb"), "",
            "The [table of every claim](claims.md) gathers the verdicts of all fifteen acts. The widgets are live when the "
            "notebooks run in Jupyter; here they appear as static snapshots."]
    (SOURCE / "index.md").write_text("\n".join(home) + "\n")
    (SOURCE / "claims.md").write_text("# Every claim of the course\n\nRebuilt from the notebooks' claim checks "
                                      "(`build/claims/registry.json`) each time the course is built.\n\n"
                                      + claims.registry_table() + "\n")
    toc = ["format: jb-book", "root: index", "chapters:"] + [f"- file: {a.notebook}" for a in ACTS] + ["- file: claims"]
    (SOURCE / "_toc.yml").write_text("\n".join(toc) + "\n")
    shutil.rmtree(OUT, ignore_errors=True)
    subprocess.run([str(Path(sys.executable).with_name("jupyter-book")), "build", str(SOURCE), "--path-output", str(OUT), "--quiet"],
                   check=True)
    print(f"site: {OUT / '_build' / 'html' / 'index.html'}")


def readme() -> None:
    path = ROOT / "README.md"
    text = path.read_text()
    counts = claims.verdict_counts()
    rows = claims.all_claims()
    results = [f"{len(rows)} claims of the study, re-measured by the notebooks: "
               + ", ".join(f"**{n} {verdict}**" for verdict, n in sorted(counts.items(), key=lambda kv: -kv[1])) + ".",
               "", "| act | claim | reported | measured | verdict |", "| --- | --- | --- | --- | --- |"]
    for r in rows:
        results.append(f"| {r['act']} | {r['claim_id']} {r['claim']} | {r['reported']} | {r['measured']} | {r['verdict']} |")
    results.append("")
    results.append("This section is generated by `python scripts/site.py readme` from `build/claims/registry.json`; "
                   "the site's claims page is built from the same file.")
    for marker, body in (("course-map", course_map(lambda act: f"notebooks/{act.notebook}.py")), ("results", "\n".join(results))):
        start, end = f"<!-- {marker}:start -->", f"<!-- {marker}:end -->"
        head, rest = text.split(start)
        _, tail = rest.split(end)
        text = f"{head}{start}\n{body}\n{end}{tail}"
    path.write_text(text)
    print("README.md: course map and results regenerated")


if __name__ == "__main__":
    {"build": build, "readme": readme}[(sys.argv[1:] or ["build"])[0]]()
