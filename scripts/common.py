"""What the build scripts share: the project's root, the course's notebooks (in the order of the act
registry), the course's Jupyter kernel, and one way of reading a command line.

    python scripts/common.py install-kernel   # register the course's kernel in this environment (scripts/_env.sh)
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: the course's Jupyter kernel, as every notebook's metadata names it
KERNEL = {"name": "crawlerlib", "display_name": "Python (crawlerlib)", "language": "python"}
#: the kernel's environment. NumPy asks the OS for transparent huge pages for every array of 4 MB or more;
#: on a virtual machine that hands freed memory back to its host in 2 MB blocks (as this course's machine
#: does) every such array is then faulted in afresh (80 MB: 270-300 ms to touch against 37-45 ms with 4 kB
#: pages; act 14 ran 2 s faster without). NumPy documents the switch; it changes no number. _env.sh sets it too.
KERNEL_ENV = {"NUMPY_MADVISE_HUGEPAGE": "0"}


def notebook_sources() -> list[Path]:
    """The jupytext sources of the course, acts then appendices, from the act registry."""
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from crawlerlib.course import NOTEBOOKS

    return [ROOT / "notebooks" / f"{name}.py" for name in NOTEBOOKS]


def longest_first(paths: list[Path]) -> list[Path]:
    """``paths`` with the notebooks that took longest on the last run (``build/executed/timings.json``) first, so that
    workers running them side by side finish together; in the given order when no run has been timed."""
    import json

    timings = ROOT / "build" / "executed" / "timings.json"
    seconds = json.loads(timings.read_text()) if timings.exists() else {}
    return sorted(paths, key=lambda p: -seconds.get(p.stem, 0.0))


def notebook_jobs(executed: Path = ROOT / "build" / "executed") -> int:
    """How many notebooks the run that wrote ``executed`` ran side by side (``notebook_jobs`` of its ``platform.json``;
    1 when it does not say): its cell timings come from a shared machine when more than one."""
    import json

    platform = executed / "platform.json"
    return json.loads(platform.read_text()).get("notebook_jobs", 1) if platform.exists() else 1


def install_kernel() -> None:
    """Register the course's kernel (this environment's Python, with :data:`KERNEL_ENV`) in this environment."""
    env = [word for name, value in KERNEL_ENV.items() for word in ("--env", name, value)]
    subprocess.run([sys.executable, "-m", "ipykernel", "install", "--sys-prefix", "--name", KERNEL["name"],
                    "--display-name", KERNEL["display_name"], *env], check=True, stdout=subprocess.DEVNULL)


@dataclass(frozen=True)
class Command:
    """A command of a script: what it does with the parsed arguments, its help, and its own arguments."""

    run: Callable[[argparse.Namespace], int | None]
    help: str
    arguments: Callable[[argparse.ArgumentParser], None] | None = None


def main(doc: str, commands: dict[str, Command], argv=None) -> int:
    """Parse ``argv`` (the process's arguments) as one of ``commands`` and run it; its exit status.

    An unknown command or argument is a usage error (exit status 2) before anything runs.
    """
    parser = argparse.ArgumentParser(description=doc.strip().splitlines()[0], epilog=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    choices = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, command in commands.items():
        sub = choices.add_parser(name, help=command.help, description=command.help)
        if command.arguments is not None:
            command.arguments(sub)
    args = parser.parse_args(argv)
    return int(commands[args.command].run(args) or 0)


if __name__ == "__main__":
    sys.exit(main(__doc__, {"install-kernel": Command(lambda args: install_kernel(), "register the course's kernel")}))
