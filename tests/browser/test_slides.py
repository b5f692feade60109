"""Act 3 presented as slides (RISE) in JupyterLab, from a fresh clone, as an instructor would.

Run all cells in the notebook view, select the ε/τ explorer, open the slideshow with Alt+R (RISE's
preview beside the notebook), walk to the explorer's slide, run its cell from the slide, drag the
τ slider and check that the explorer's picture on the slide is redrawn. Screenshots are saved.

The widgets are live in the slides because the project pins ipywidgets 8.1.2 with JupyterLab
manager 3.0.10 (see pyproject.toml): later managers import ``@jupyterlab/console``, which RISE's
slide app does not share, and no widget renders there (jupyterlab-contrib/rise#119, #126).
"""

import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "build" / "artifacts"


def _open_act3_slides(browser, base, token):
    page = browser.new_page(viewport={"width": 1500, "height": 1000})
    page.goto(f"{base}/lab/tree/notebooks/03_first_contact.py?token={token}")
    page.wait_for_selector(".jp-Notebook", timeout=60_000)
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator, .jp-Toolbar-kernelStatus, .jp-KernelStatus", timeout=60_000)
    time.sleep(2)
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_text("Run All Cells", exact=True).click()
    page.locator(".widget-slider", has_text="τ (softmax)").wait_for(timeout=240_000)
    deadline = time.time() + 240
    while page.locator(".jp-InputPrompt", has_text="[*]").count() and time.time() < deadline:
        time.sleep(0.5)
    page.locator(".jp-CodeCell", has_text="EpsilonTauExplorer").first.locator(".jp-InputPrompt").click()
    page.keyboard.press("Escape")
    page.keyboard.press("Alt+r")  # RISE: the slideshow of this notebook, opened at the selected cell's slide
    slides = page.frame_locator("iframe")
    slides.locator(".reveal .slides").wait_for(timeout=60_000)
    time.sleep(2)
    return page, slides


def test_act3_presents_as_slides_with_a_live_tau_slider(browser, jupyter_lab_on_clone):
    base, token, _ = jupyter_lab_on_clone
    page, slides = _open_act3_slides(browser, base, token)
    try:
        current = slides.locator("section.present").last  # reveal.js marks the stack and the slide in it
        code = current.locator(".jp-CodeCell", has_text="EpsilonTauExplorer")
        deadline = time.time() + 60  # reveal.js goes to the selected cell's slide once the notebook has rendered
        while code.count() == 0 and time.time() < deadline:
            time.sleep(0.5)
        for _ in range(40):  # if it opened elsewhere, walk the talk to the explorer's slide, as a presenter would
            if code.count():
                break
            slides.locator(".reveal").first.press("ArrowRight")
            time.sleep(0.3)
        assert code.count() == 1, "the slideshow has a slide with the ε/τ explorer"
        code.first.locator(".jp-InputPrompt").click(force=True)
        page.keyboard.press("Control+Enter")  # run it from the slide, in the notebook's kernel
        slider = current.locator(".widget-slider", has_text="τ (softmax)")
        slider.wait_for(timeout=60_000)
        image = current.locator(".widget-image").first
        image.wait_for(timeout=20_000)
        assert (image.bounding_box() or {}).get("height", 0) > 50, "the explorer's picture is on its slide"
        # the set-up answers JupyterLab's "fetch the news?" question (scripts/_env.sh): no toast over the slides
        assert page.get_by_text("Would you like to get notified").count() == 0, "JupyterLab's news prompt is showing"
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "act3_slides_explorer.png"))
        before = image.get_attribute("src")
        readout = slider.locator(".widget-readout").inner_text()
        box = slider.locator(".noUi-handle").bounding_box()
        page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        page.mouse.down()
        page.mouse.move(box["x"] + box["width"] / 2 + 100, box["y"] + box["height"] / 2, steps=10)
        page.mouse.up()
        deadline = time.time() + 20
        while image.get_attribute("src") == before and time.time() < deadline:
            time.sleep(0.25)
        page.screenshot(path=str(ARTIFACTS / "act3_slides_explorer_tau_moved.png"))
        assert slider.locator(".widget-readout").inner_text() != readout, "dragging the handle moved τ"
        assert image.get_attribute("src") != before, "the explorer redrew its picture on the slide for the new τ"
    finally:
        page.close()
