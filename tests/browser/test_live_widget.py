"""Act 3 in a real browser, the way the README tells a student to open it.

JupyterLab is started on a fresh clone of the course; the test double-clicks ``notebooks/`` and
then ``03_first_contact.py`` in the file browser (the set-up makes jupytext's notebook view the
default for Python files), runs all cells, drags the τ slider of the ε/τ explorer, saves, and
checks that the picture changed and that the clone's ``git status`` is still clean: saving
rewrote no source and running rewrote no committed figure with different bytes.
"""

import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ARTIFACTS = ROOT / "build" / "artifacts"


def _git_status(folder: Path) -> str:
    return subprocess.run(["git", "status", "--porcelain"], cwd=folder, capture_output=True, text=True, check=True).stdout


def _drag(page, handle, dx: float) -> None:
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + dx, y, steps=10)
    page.mouse.up()


def test_double_click_run_move_tau_save_leaves_the_checkout_clean(browser, jupyter_lab_on_clone):
    base, token, clone = jupyter_lab_on_clone
    assert _git_status(clone) == "", "the fresh clone starts clean"
    page = browser.new_page(viewport={"width": 1400, "height": 1000})
    requests = []
    page.on("request", lambda request: requests.append(request.url))
    page.goto(f"{base}/lab?token={token}")
    page.locator(".jp-DirListing-item", has_text="notebooks").first.dblclick(timeout=60_000)
    page.locator(".jp-DirListing-item", has_text="03_first_contact.py").first.dblclick(timeout=30_000)

    page.wait_for_selector(".jp-Notebook", timeout=60_000)  # a notebook, not a script in the text editor
    assert page.locator(".jp-FileEditor").count() == 0, "the .py opened as a script"
    page.wait_for_selector(".jp-Notebook-ExecutionIndicator, .jp-Toolbar-kernelStatus, .jp-KernelStatus", timeout=60_000)
    time.sleep(2)  # let the kernel connect
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_text("Run All Cells", exact=True).click()

    slider = page.locator(".widget-slider", has_text="τ (softmax)")
    slider.wait_for(timeout=240_000)
    # wait until every cell has run (no prompt shows "[*]"): outputs rendering below would move the slider
    deadline = time.time() + 240
    while page.locator(".jp-InputPrompt", has_text="[*]").count() and time.time() < deadline:
        time.sleep(0.5)
    image = page.locator(".jupyter-widgets img, .widget-image").first
    image.wait_for(timeout=60_000)
    slider.scroll_into_view_if_needed()
    time.sleep(1)  # let the layout settle after scrolling
    before, readout_before = image.get_attribute("src"), slider.locator(".widget-readout").inner_text()
    for attempt in range(3):  # a drag that starts while the page still moves can miss the handle: try again
        _drag(page, slider.locator(".noUi-handle"), 120 - 40 * attempt)
        deadline = time.time() + 3
        while slider.locator(".widget-readout").inner_text() == readout_before and time.time() < deadline:
            time.sleep(0.2)
        if slider.locator(".widget-readout").inner_text() != readout_before:
            break
        slider.scroll_into_view_if_needed()
    deadline = time.time() + 30  # the kernel recomputes and sends the new picture
    while image.get_attribute("src") == before and time.time() < deadline:
        time.sleep(0.25)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "act3_tau_slider.png"), full_page=False)
    assert slider.locator(".widget-readout").inner_text() != readout_before
    assert image.get_attribute("src") != before, "moving τ did not redraw the explorer"

    page.locator(".jp-Notebook").first.click()
    page.keyboard.press("Control+s")
    paired = clone / "notebooks" / "03_first_contact.ipynb"
    deadline = time.time() + 30
    while not paired.exists() and time.time() < deadline:
        time.sleep(0.25)
    time.sleep(1)
    assert paired.exists(), "saving wrote the paired notebook"
    assert _git_status(clone) == "", "opening, running and saving act 3 changed tracked files"
    outside = [u for u in requests if not u.startswith(("http://127.0.0.1", "ws://127.0.0.1", "data:", "blob:"))]
    assert not outside, f"requests left localhost: {outside[:5]}"
    page.close()
