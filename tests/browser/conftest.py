"""Fixtures for real-browser tests: a JupyterLab server and headless Debian Chromium.

Playwright (from PyPI) drives the system browser through ``executable_path``; nothing is
downloaded. The server and the browser are started and stopped by the fixtures.
"""

import os
import secrets
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

CHROMIUM = os.environ.get("CRAWLERLIB_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
ROOT = Path(__file__).resolve().parents[2]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="session")
def browser():
    if not Path(CHROMIUM).exists():
        pytest.skip(f"no Chromium at {CHROMIUM} (scripts/test.sh installs Debian's chromium when run as root)")
    playwright = pytest.importorskip("playwright.sync_api")
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=[
            "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
            "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage"])
        yield browser
        browser.close()


def _start_lab(root: Path, logs: Path, project_root: Path):
    """Start JupyterLab on 127.0.0.1 serving ``root``; returns (process, base_url, token, log file)."""
    port, token = _free_port(), secrets.token_hex(16)
    env = dict(os.environ, MPLBACKEND="Agg", CRAWLERLIB_ROOT=str(project_root), JUPYTER_CONFIG_DIR=str(logs / ".jupyter"))
    log = open(logs / "jupyter.log", "w")
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyter", "lab", "--no-browser", "--ip=127.0.0.1", f"--port={port}",
         f"--IdentityProvider.token={token}", f"--ServerApp.root_dir={root}", "--ServerApp.open_browser=False",
         "--LabApp.news_url=", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]
        + (["--allow-root"] if os.geteuid() == 0 else []),
        stdout=log, stderr=subprocess.STDOUT, env=env)
    base = f"http://127.0.0.1:{port}"
    deadline = time.time() + 60
    while True:
        try:
            urllib.request.urlopen(f"{base}/api/status?token={token}", timeout=2)
            return server, base, token, log
        except OSError:
            if time.time() > deadline or server.poll() is not None:
                server.kill()
                raise RuntimeError("JupyterLab did not start: " + (logs / "jupyter.log").read_text()[-2000:]) from None
            time.sleep(0.5)


def _stop_lab(server, log) -> None:
    server.terminate()
    try:
        server.wait(timeout=20)
    except subprocess.TimeoutExpired:
        server.kill()
    log.close()


@pytest.fixture
def jupyter_lab(tmp_path):
    """A JupyterLab server on 127.0.0.1 serving ``tmp_path``; yields (base_url, token, folder)."""
    server, base, token, log = _start_lab(tmp_path, tmp_path, ROOT)
    try:
        yield base, token, tmp_path
    finally:
        _stop_lab(server, log)


@pytest.fixture
def jupyter_lab_on_clone(tmp_path):
    """JupyterLab on a fresh ``git clone`` of the course's committed state (what a student has);
    yields (base_url, token, clone). Outputs the notebooks write (figures, build/) go to the clone."""
    clone = tmp_path / "course"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    logs = tmp_path / "logs"
    logs.mkdir()
    server, base, token, log = _start_lab(clone, logs, clone)
    try:
        yield base, token, clone
    finally:
        _stop_lab(server, log)
