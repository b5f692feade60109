"""The built static site in a real browser: course map, act pages with their figures, no outside requests."""

import functools
import http.server
import socketserver
import threading
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE = ROOT / "build" / "site" / "_build" / "html"
ARTIFACTS = ROOT / "build" / "artifacts"


@pytest.fixture
def site_url():
    if not (SITE / "index.html").exists():
        pytest.skip(f"no site at {SITE} (scripts/build.sh builds it)")
    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(SITE))
    handler.log_message = lambda *args: None
    with socketserver.TCPServer(("127.0.0.1", 0), handler) as server:
        thread = threading.Thread(target=server.serve_forever, daemon=True)
        thread.start()
        yield f"http://127.0.0.1:{server.server_address[1]}"
        server.shutdown()


def _loaded_images(page):
    return page.evaluate("Array.from(document.images).map(i => [i.getAttribute('src') || '', i.complete && i.naturalWidth > 0])")


def test_home_page_act_pages_and_claims(browser, site_url):
    page = browser.new_page(viewport={"width": 1300, "height": 1000})
    requests = []
    page.on("request", lambda request: requests.append(request.url))
    ARTIFACTS.mkdir(parents=True, exist_ok=True)

    page.goto(f"{site_url}/index.html")
    page.wait_for_load_state("networkidle")
    rows = page.locator("table tbody tr")
    assert rows.count() == 15, "the course map lists every act"
    assert "Teaching a Robot Arm to Crawl" in page.title()
    images = _loaded_images(page)
    assert len(images) >= 15 and all(ok for _, ok in images), [src for src, ok in images if not ok]
    page.screenshot(path=str(ARTIFACTS / "site_home.png"))

    page.locator("table tbody tr").nth(10).locator("a").first.click()  # act 11
    page.wait_for_load_state("networkidle")
    assert "reckoning" in page.url
    assert page.get_by_text("C11.5").count() >= 1, "the act page shows its claim table"
    figures = [(src, ok) for src, ok in _loaded_images(page) if src.startswith("data:") or "_images" in src]
    assert figures and all(ok for _, ok in figures)
    assert page.locator("a.right-next").count() == 1 and page.locator("a.left-prev").count() == 1
    page.screenshot(path=str(ARTIFACTS / "site_act11.png"), full_page=False)

    page.locator("a.left-prev").click()  # act 10 … then straight to act 3 for its math
    page.goto(f"{site_url}/03_first_contact.html")
    page.wait_for_selector("mjx-container", timeout=20_000)  # MathJax, served by the site itself, rendered the formula

    page.goto(f"{site_url}/claims.html")
    assert page.locator("table tbody tr").count() >= 40

    outside = [u for u in requests if not u.startswith((site_url, "data:", "blob:", "about:"))]
    assert not outside, f"requests left localhost: {outside[:5]}"
    page.close()
