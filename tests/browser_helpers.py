"""Headless chromium for tests that look at pages as a person would (report, animations)."""

from __future__ import annotations

import base64
import html
import os
import re
import shutil
import signal
import subprocess
import tempfile
import warnings
from pathlib import Path

import pytest

_FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader", "--use-angle=swiftshader",
          "--hide-scrollbars", "--mute-audio", "--no-first-run", "--disable-extensions"]

# Clicks through a Snakemake report: every category, and in it every result's information button
# (which opens its caption), one subcategory at a time; appends what the page shows to <pre id="landsafe-probe">.
REPORT_PROBE = r"""<script>
window.addEventListener('load', () => {
  const out = document.createElement('pre'); out.id = 'landsafe-probe';
  const wait = (ms) => new Promise(r => setTimeout(r, ms));
  // a large report renders slowly on a loaded machine: poll for what a click should show
  const until = async (cond) => { for (let k = 0; k < 50 && !cond(); k++) await wait(100); return cond(); };
  const click = async (txt, sel) => {
    const els = [...document.querySelectorAll(sel || 'a')].filter(e => e.textContent.trim() === txt && !e.closest('tbody'));
    if (!els.length) return false;
    const el = els[els.length - 1];
    (el.control || el).click(); await wait(200); return true;
  };
  // open a subcategory and select the label values of one result (a label that varies inside a
  // subcategory, e.g. figure = ECDF | QQ, is a toggle above the table)
  const open = async (cat, sub, labels) => {
    await click('Results');
    if (!(await click(cat))) return false;
    if (sub !== 'Other' && !(await click(sub))) return false;
    for (const v of Object.values(labels)) await click(String(v), 'a, button, label');
    return true;
  };
  const labelsOf = (path) => results[path].labels || {};
  (async () => {
    await wait(1500);
    for (const cat of Object.keys(categories)) {
      for (const sub of Object.keys(categories[cat])) {
        for (const path of categories[cat][sub]) {
          const labels = labelsOf(path);
          if (!(await open(cat, sub, labels))) { out.textContent += '\nMISSING ' + cat + ' / ' + sub + '\n'; continue; }
          await until(() => document.querySelectorAll('tbody tr').length > 0);
          const rows = document.querySelectorAll('tbody tr').length;
          out.textContent += '\n=== ' + cat + ' / ' + sub + ' ' + path + ' (' + rows + ' rows)\n' + document.body.innerText;
          for (let i = 0; i < rows; i++) {
            await open(cat, sub, labels);
            await until(() => document.querySelectorAll('tbody tr').length > i);
            const row = document.querySelectorAll('tbody tr')[i];
            const info = row && row.querySelector('a[iconname^="information"]');
            if (!info) continue;
            info.click();
            await until(() => document.body.innerText.includes('DESCRIPTION'));
            out.textContent += '\n--- row ' + i + '\n' + document.body.innerText;
          }
        }
      }
    }
    out.textContent += '\nPROBE DONE\n';
    document.body.appendChild(out);
  })();
});
</script>"""


def chromium() -> str | None:
    """Path of Debian's chromium (or google-chrome), None if absent."""
    return shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")


def require_chromium() -> str:
    """chromium's path; skips without it, fails instead when LANDSAFE_REQUIRE_BROWSER=1 (.ci/run)."""
    exe = chromium()
    if exe is None:
        if os.environ.get("LANDSAFE_REQUIRE_BROWSER") == "1":
            pytest.fail("chromium is absent but LANDSAFE_REQUIRE_BROWSER=1 (.ci/run installs it)")
        pytest.skip("chromium is absent (apt-get install -y chromium)")
    return exe


def _run(exe: str, args: list[str], timeout: float = 180, attempts: int = 3) -> subprocess.CompletedProcess:
    """Run chromium with a fresh profile; a run that outlives ``timeout`` seconds is killed with its
    whole process group and started again, up to ``attempts`` times.

    Why: headless chromium with ``--virtual-time-budget`` can hang (see ``screenshot``); a retry
    changes nothing the tests assert."""
    for attempt in range(1, attempts + 1):
        with tempfile.TemporaryDirectory() as profile:
            proc = subprocess.Popen([exe, *_FLAGS, f"--user-data-dir={profile}", *args], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, start_new_session=True)
            try:
                out, err = proc.communicate(timeout=timeout)
                return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                out, err = proc.communicate()
                if attempt == attempts:
                    pytest.fail(f"chromium did not finish in {timeout} s, {attempts} times: {err[-2000:]}")
                warnings.warn(f"chromium hung for {timeout} s (attempt {attempt} of {attempts}); started again")
    raise AssertionError("unreachable")


def probe_text(exe: str, page: Path, script: str, budget_ms: int = 300000) -> str:
    """What ``script`` (injected before </body> of a copy of ``page``) put in #landsafe-probe."""
    text = page.read_text()
    cut = text.rfind("</body>")
    with tempfile.TemporaryDirectory() as tmp:
        probe = Path(tmp) / page.name
        probe.write_text(text[:cut] + script + text[cut:])
        proc = _run(exe, [f"--virtual-time-budget={budget_ms}", "--dump-dom", probe.as_uri()])
    match = re.search(r'<pre id="landsafe-probe">(.*?)</pre>', proc.stdout, re.S)
    assert match, f"the probe did not run in chromium: {proc.stderr[-2000:]}"
    return html.unescape(match.group(1))


def screenshot(exe: str, page: Path, png: Path, size=(1000, 700)) -> Path:
    """A screenshot of ``page`` once it has loaded, in real time.

    Why no ``--virtual-time-budget``: on a Meshcat page (WebGL, a requestAnimationFrame loop) chromium
    156's virtual time deadlocks for some budgets: 2000 ms hung on every try here, 8000 ms rendered
    in 4-9 s here and hung three times running in CI. Without it the same page gives the same pixels
    in 2-3 s."""
    proc = _run(exe, [f"--window-size={size[0]},{size[1]}", f"--screenshot={png}", page.as_uri()], timeout=90)
    assert png.is_file(), f"chromium wrote no screenshot: {proc.stderr[-2000:]}"
    return png


def scene_bytes(page: str) -> bytes:
    """The Meshcat commands embedded in a StaticHtml page (base64 msgpack blobs), concatenated."""
    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", page)
    return b"".join(base64.b64decode(b) for b in blobs)
