"""Run the tutorials of docs/tutorials/ as written: their code blocks titled "... (tested)".

A tutorial marks the commands a test runs with a fenced block ```` ```bash title="... (tested)" ````
(the title is shown on the site); other blocks (the full study, starting a cluster) are shown
only. The blocks of a page run in page order, each with bash ``set -euo pipefail`` in the
workflow directory, so a failing command fails the block.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
TUTORIALS = REPO / "docs" / "tutorials"
TESTED = "(tested)"
_BLOCK = re.compile(r'^```bash title="([^"]*)"\n(.*?)^```\s*$', re.M | re.S)


def code_blocks(page: str | Path) -> list[tuple[str, str]]:
    """(title, commands) of every titled bash block of a tutorial page, in page order."""
    return _BLOCK.findall((TUTORIALS / page).read_text())


def runnable_blocks(page: str | Path) -> list[tuple[str, str]]:
    """The blocks of ``page`` a test runs: those titled '... (tested)'."""
    return [(title, code) for title, code in code_blocks(page) if TESTED in title]


def run_tutorial(page: str | Path, workdir: Path, timeout: float = 1800) -> str:
    """Run the tested blocks of ``page`` in ``workdir``; their output (stdout + stderr).

    ``python`` and ``snakemake`` are this interpreter's (its bin directory first on PATH);
    PYTHONHASHSEED=0 as for every workflow test. A failing block raises AssertionError naming
    the page and the block's title, with the end of its output."""
    env = {**os.environ, "PYTHONHASHSEED": "0",
           "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    blocks = runnable_blocks(page)
    assert blocks, f"{page}: no code block titled '... {TESTED}'"
    log = []
    for title, code in blocks:
        proc = subprocess.run(["bash", "-c", "set -euo pipefail\n" + code], cwd=workdir, env=env,
                              capture_output=True, text=True, timeout=timeout)
        log.append(f"### {page}: {title}\n{proc.stdout}{proc.stderr}")
        if proc.returncode != 0:
            raise AssertionError(f"{page}, block '{title}' failed ({proc.returncode}):\n"
                                 f"{proc.stdout[-4000:]}\n{proc.stderr[-6000:]}")
    return "\n".join(log)


def node_cpus() -> int | None:
    """CPUs of the first idle SLURM node, or None when no SLURM controller answers."""
    if shutil.which("sinfo") is None:
        return None
    proc = subprocess.run(["sinfo", "-h", "-N", "-o", "%c %T"], capture_output=True, text=True, timeout=30)
    for line in proc.stdout.splitlines():
        cpus, state = line.split()[:2]
        if state.rstrip("*") in {"idle", "mixed"}:
            return int(cpus)
    return None
