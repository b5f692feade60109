"""Act 3 in a real browser: run it in JupyterLab, move the τ slider, see the output change."""

import time
from pathlib import Path

import jupytext
import nbformat

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "build" / "artifacts"


def _notebook(folder, stem):
    nb = jupytext.read(ROOT / "notebooks" / f"{stem}.py")
    nb.metadata["kernelspec"] = {"name": "crawlerlib", "display_name": "Python (crawlerlib)", "language": "python"}
    nbformat.write(nb, folder / f"{stem}.ipynb")
    return f"{stem}.ipynb"


def test_tau_slider_redraws_the_explorer(browser, jupyter_lab):
    base, token, folder = jupyter_lab
    name = _notebook(folder, "03_first_contact")
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    requests = []
    page.on("request", lambda request: requests.append(request.url))
    page.goto(f"{base}/lab/tree/{name}?token={token}")
    page.wait_for_selector(".jp-Notebook", timeout=60_000)
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator, .jp-Toolbar-kernelStatus, .jp-KernelStatus", timeout=60_000)
    time.sleep(2)  # let the kernel connect
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_text("Run All Cells", exact=True).click()

    slider = page.locator(".widget-slider", has_text="τ (softmax)")
    slider.wait_for(timeout=240_000)
    image = page.locator(".jupyter-widgets img, .widget-image").first
    image.wait_for(timeout=60_000)
    slider.scroll_into_view_if_needed()
    before = image.get_attribute("src")
    readout_before = slider.locator(".widget-readout").inner_text()

    handle = slider.locator(".noUi-handle")
    box = handle.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] / 2 + 120, box["y"] + box["height"] / 2, steps=10)
    page.mouse.up()

    deadline = time.time() + 30
    while image.get_attribute("src") == before and time.time() < deadline:
        time.sleep(0.25)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "act3_tau_slider.png"), full_page=False)
    assert slider.locator(".widget-readout").inner_text() != readout_before
    assert image.get_attribute("src") != before, "moving τ did not redraw the explorer"
    outside = [u for u in requests if not u.startswith(("http://127.0.0.1", "ws://127.0.0.1", "data:", "blob:"))]
    assert not outside, f"requests left localhost: {outside[:5]}"
    page.close()
