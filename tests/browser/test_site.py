"""The built static site in a real browser, page by page, as a reader sees it.

For every page of the site: no console error, no cell showing an error or a traceback (a site built
from a run in which a cell failed must not pass), no request leaving localhost, every image loaded,
every cell output non-empty (a widget shows its snapshot), every claim table an HTML table, and
no raw TeX or pipe-table text left in what the reader sees. Screenshots go to build/artifacts/.
"""

import functools
import http.server
import re
import socketserver
import threading
from pathlib import Path

import pytest

from crawlerlib.course import ACTS
from crawlerlib.course.exercises import EXERCISES

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "build" / "site" / "_build" / "html"
ARTIFACTS = ROOT / "build" / "artifacts"
PAGES = ["index", *(act.notebook for act in ACTS), "claims"]
EXERCISE_ACTS = [act.notebook for act in ACTS if str(act.number) in {e.split(".")[0] for e in EXERCISES}]
WIDGET_ACTS = [act.notebook for act in ACTS if act.widgets]  # the course registry lists every widget moment
RAW_TEX = re.compile(r"\$[^$\n]{1,200}\$|\\(frac|sqrt|alpha|gamma|max|sum)\b")

READ_PAGE = r"""() => {
  const outputs = Array.from(document.querySelectorAll('.cell_output')).map(o =>
      [o.innerText.trim().length, o.querySelectorAll('img, table, svg, mjx-container').length]);
  const images = Array.from(document.images).map(i => [i.getAttribute('src') || '', i.complete && i.naturalWidth > 0]);
  const main = (document.querySelector('main') || document.body).cloneNode(true);
  main.querySelectorAll('.cell_input, pre, code, script, style').forEach(e => e.remove());  // code is not prose
  document.body.appendChild(main);  // innerText needs a rendered element
  const text = main.innerText;
  main.remove();
  const failed = Array.from(document.querySelectorAll('.cell_output')).filter(o =>
      o.querySelector('.traceback, .output.error') || /Traceback \(most recent call last\)/.test(o.innerText));
  return {outputs, images, text, tables: document.querySelectorAll('main table').length,
          failed: failed.map(o => o.innerText.trim().slice(0, 300)),
          claimTables: Array.from(document.querySelectorAll('main table')).filter(t => /verdict/.test(t.innerText)).length,
          snapshots: document.querySelectorAll('figure.widget-snapshot img').length,
          solutions: document.querySelectorAll('.tag_exercise').length,
          solutionsOpen: Array.from(document.querySelectorAll('.tag_exercise')).filter(c =>
              c.querySelector('details[open]') || !c.querySelector('details')).length,
          math: document.querySelectorAll('mjx-container').length};
}"""


@pytest.fixture(scope="module")
def site_url():
    if not (SITE / "index.html").exists():
        pytest.skip(f"no site at {SITE} (scripts/build.sh builds it)")
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    handler = functools.partial(Quiet, directory=str(SITE))
    with socketserver.TCPServer(("127.0.0.1", 0), handler) as server:
        thread = threading.Thread(target=server.serve_forever, daemon=True)
        thread.start()
        yield f"http://127.0.0.1:{server.server_address[1]}"
        server.shutdown()


def _open(browser, url):
    page = browser.new_page(viewport={"width": 1300, "height": 1000})
    problems = {"requests": [], "errors": []}
    page.on("request", lambda request: problems["requests"].append(request.url))
    page.on("console", lambda msg: problems["errors"].append(msg.text) if msg.type == "error" else None)
    page.on("pageerror", lambda error: problems["errors"].append(str(error)))
    response = page.goto(url)
    assert response is not None and response.ok, f"{url} answered {response and response.status}"
    page.wait_for_load_state("networkidle")
    if page.locator("main .math, main .MathJax_Preview, main mjx-container").count():
        page.wait_for_selector("mjx-container", state="attached", timeout=20_000)  # MathJax, served by the site itself
        page.wait_for_timeout(300)
    return page, problems


@pytest.mark.parametrize("name", PAGES)
def test_every_page_reads_cleanly(browser, site_url, name):
    page, problems = _open(browser, f"{site_url}/{name}.html")
    seen = page.evaluate(READ_PAGE)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"site_{name}.png"), full_page=False)

    assert not problems["errors"], f"console errors on {name}: {problems['errors'][:3]}"
    assert not seen["failed"], f"{name} shows a cell that failed (a traceback or an error output): {seen['failed'][:2]}"
    outside = [u for u in problems["requests"] if not u.startswith((site_url, "data:", "blob:", "about:"))]
    assert not outside, f"requests left localhost: {outside[:5]}"
    assert all(ok for _, ok in seen["images"]), [src[:80] for src, ok in seen["images"] if not ok]
    empty = [i for i, (chars, media) in enumerate(seen["outputs"]) if chars == 0 and media == 0]
    assert not empty, f"{name}: cell outputs {empty} show nothing"
    assert not RAW_TEX.findall(seen["text"]), f"{name}: raw TeX in the page: {RAW_TEX.findall(seen['text'])[:3]}"
    assert "| --- |" not in seen["text"], f"{name}: a table printed as pipe text"
    if name in EXERCISE_ACTS:
        assert seen["solutions"] >= 1, f"{name}: its exercises are missing"
        assert seen["solutionsOpen"] == 0, f"{name}: a solution is shown open; it must be collapsed until asked for"
    if name in WIDGET_ACTS:
        assert seen["snapshots"] >= 1, f"{name}: the widget's snapshot is missing"
    if name == "index":
        assert page.locator("table tbody tr").count() == len(ACTS), "the course map lists every act"
        assert "Teaching a Robot Arm to Crawl" in page.title()
    elif name == "claims":
        assert page.locator("table tbody tr").count() >= 40
    else:
        assert seen["claimTables"] >= 1, f"{name}: the claim check is not an HTML table"
        assert len(seen["images"]) >= 1
    page.close()


def test_navigation_between_acts(browser, site_url):
    page, _ = _open(browser, f"{site_url}/index.html")
    page.locator("table tbody tr").nth(10).locator("a").first.click()  # act 11
    page.wait_for_load_state("networkidle")
    assert "reckoning" in page.url
    assert page.locator("a.right-next").count() == 1 and page.locator("a.left-prev").count() == 1
    page.locator("a.left-prev").click()
    page.wait_for_load_state("networkidle")
    assert "function_approximation" in page.url
    page.close()
