"""Act 3 presented as slides (RISE) in JupyterLab, from a fresh clone, as an instructor would.

Run all cells in the notebook view, select the ε/τ explorer, open the slideshow with Alt+R (RISE's
preview beside the notebook), run the explorer's cell from its slide, and check what the slide
shows. A screenshot is saved.

jupyterlab-rise 0.43 does not render ipywidgets 8 views in its slide app (an open upstream issue,
jupyterlab-contrib/rise#119 and #126): the slide shows the widget's static snapshot, and the live
controls stay in the notebook view. The live-τ check below is therefore an expected failure,
``strict`` so that it turns into a failure, and is noticed, once an upstream release fixes it.
"""

import time
from pathlib import Path

import pytest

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


def test_act3_presents_as_slides_and_its_explorer_runs_from_its_slide(browser, jupyter_lab_on_clone):
    base, token, _ = jupyter_lab_on_clone
    page, slides = _open_act3_slides(browser, base, token)
    current = slides.locator("section.present")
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
    shown = current.locator(".jp-OutputArea-output img").first
    shown.wait_for(timeout=60_000)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "act3_slides_explorer.png"))
    assert (shown.bounding_box() or {}).get("height", 0) > 50, "the explorer's picture is on its slide"
    page.close()


@pytest.mark.xfail(strict=True, reason="jupyterlab-rise 0.43 renders no ipywidgets 8 views in slides (upstream #119, #126)")
def test_the_tau_slider_is_live_in_the_slideshow(browser, jupyter_lab_on_clone):
    base, token, _ = jupyter_lab_on_clone
    page, slides = _open_act3_slides(browser, base, token)
    try:
        current = slides.locator("section.present")
        current.locator(".jp-CodeCell", has_text="EpsilonTauExplorer").first.locator(".jp-InputPrompt").click(force=True)
        page.keyboard.press("Control+Enter")
        slider = current.locator(".widget-slider", has_text="τ (softmax)")
        slider.wait_for(timeout=20_000)
        image = current.locator(".widget-image, .jupyter-widgets img").first
        before = image.get_attribute("src")
        box = slider.locator(".noUi-handle").bounding_box()
        page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
        page.mouse.down()
        page.mouse.move(box["x"] + box["width"] / 2 + 100, box["y"] + box["height"] / 2, steps=10)
        page.mouse.up()
        deadline = time.time() + 20
        while image.get_attribute("src") == before and time.time() < deadline:
            time.sleep(0.25)
        assert image.get_attribute("src") != before
    finally:
        page.close()
