"""The documentation site's figures, made from a results directory of the workflow.

    python docs/scripts/figures.py RESULTS OUT [--workflow DIR] [--configfile FILE] [--site NAME]

The committed PNGs in ``docs/figures/`` come from the default case study::

    snakemake --cores all
    python docs/scripts/figures.py results docs/figures

and, as a two-minute rehearsal, from the CI case study with ``--configfile config/ci.yaml`` on both
commands. Written, each at most
``MAX_BYTES``:

- ``drop_test.png``: a still of the Meshcat animation of drop test 1
  (``validation/lem4c/test1.html``) in headless chromium;
- ``drop_test_series.png``: the drop test's time series against the thesis (Figs. 5-4/5-5);
- ``failure_maps.png``, ``contributions.png``: the site's failure maps (Fig. 8-9) and
  P_land,i P_fail|i per cell (eq. 1.3);
- ``pfail_{group}.png``: P_fail(slope) of each analysis group (Fig. 8-6);
- ``dispersion_contours.png``: P0 and P1 (with HDA) over the hillshade (8.3);
- ``rulegraph.png``: ``snakemake --rulegraph`` drawn by graphviz ``dot``.

The site builds from the committed PNGs; this script needs chromium and graphviz only when
it is run.
"""

from __future__ import annotations

import argparse
import io
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from PIL import Image

#: Largest PNG committed to docs/figures (bytes): the repository stays small.
MAX_BYTES = 300_000
#: Widest figure (px): the site's content column is narrower than this.
MAX_WIDTH = 1400


def small_png(source: Path | bytes, dest: Path, max_bytes: int = MAX_BYTES) -> Path:
    """Write ``source`` (a PNG file or its bytes) to ``dest`` as a PNG of at most ``max_bytes``:
    narrowed to MAX_WIDTH, then to fewer colours, then halved in size until it fits."""
    image = Image.open(io.BytesIO(source) if isinstance(source, bytes) else source).convert("RGB")
    if image.width > MAX_WIDTH:
        image = image.resize((MAX_WIDTH, round(image.height * MAX_WIDTH / image.width)), Image.LANCZOS)
    for colours in (None, 256, 64):
        candidate = image if colours is None else image.quantize(colours)
        buffer = io.BytesIO()
        candidate.save(buffer, format="PNG", optimize=True)
        if buffer.tell() <= max_bytes:
            dest.write_bytes(buffer.getvalue())
            return dest
    return small_png(_halved(image), dest, max_bytes)


def _halved(image: Image.Image) -> bytes:
    buffer = io.BytesIO()
    image.resize((image.width // 2, image.height // 2), Image.LANCZOS).save(buffer, format="PNG")
    return buffer.getvalue()


def chromium_still(page: Path, dest: Path, size=(1000, 700)) -> Path:
    """A screenshot of an HTML page once loaded (real time: a Meshcat page deadlocks chromium's
    virtual time, tests/browser_helpers.py)."""
    exe = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
    if exe is None:
        raise SystemExit("chromium is needed for the drop-test still (apt-get install -y chromium)")
    with tempfile.TemporaryDirectory() as tmp:
        shot = Path(tmp) / "shot.png"
        subprocess.run([exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
                        "--use-angle=swiftshader", "--hide-scrollbars", "--no-first-run", f"--user-data-dir={tmp}",
                        f"--window-size={size[0]},{size[1]}", f"--screenshot={shot}", page.resolve().as_uri()],
                       check=True, capture_output=True, timeout=120)
        return small_png(shot, dest)


def rulegraph(workflow: Path, configfile: str | None, dest: Path) -> Path:
    """``snakemake --rulegraph`` of the workflow in ``workflow``, drawn by graphviz ``dot``."""
    if shutil.which("dot") is None:
        raise SystemExit("graphviz `dot` is needed for the rule graph (apt-get install -y graphviz)")
    args = [sys.executable, "-m", "snakemake", "--rulegraph", "--quiet", "all"]
    if configfile:
        args += ["--configfile", configfile]
    graph = subprocess.run(args, cwd=workflow, check=True, capture_output=True, text=True).stdout
    graph = graph[graph.index("digraph"):]  # anything snakemake logged before the graph
    png = subprocess.run(["dot", "-Tpng", "-Gdpi=80"], input=graph.encode(), check=True, capture_output=True).stdout
    return small_png(png, dest)


def the_site(results: Path, site: str | None) -> str:
    """The assessed site: ``site`` or the only one under results/assessment."""
    found = sorted(p.name for p in (results / "assessment").iterdir() if p.is_dir())
    if site is None and len(found) == 1:
        return found[0]
    if site not in found:
        raise SystemExit(f"--site: choose one of {found} (results/assessment/)")
    return site


def make_figures(results: Path, out: Path, workflow: Path, configfile: str | None, site: str | None) -> list[Path]:
    """Every figure of the site's Figures page, from ``results`` into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    site = the_site(results, site)
    copies = {
        "drop_test_series.png": results / "validation" / "lem4c" / "test1.png",
        "failure_maps.png": results / "assessment" / site / "failure_maps.png",
        "contributions.png": results / "assessment" / site / "contributions.png",
        "dispersion_contours.png": results / "dispersion" / site / "contours.png",
    }
    copies |= {f"pfail_{p.name[:-len('_pfail.png')]}.png": p
               for p in sorted((results / "statistics" / "plots").glob("*_pfail.png"))}
    missing = [str(p) for p in copies.values() if not p.is_file()]
    if missing:
        raise SystemExit(f"not in {results}: {missing} (run the workflow first)")
    written = [small_png(src, out / name) for name, src in copies.items()]
    written.append(chromium_still(results / "validation" / "lem4c" / "test1.html", out / "drop_test.png"))
    written.append(rulegraph(workflow, configfile, out / "rulegraph.png"))
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", type=Path, help="a results directory of the workflow")
    parser.add_argument("out", type=Path, help="where the PNGs go (docs/figures)")
    parser.add_argument("--workflow", type=Path, default=Path.cwd(), help="workflow directory (rule graph)")
    parser.add_argument("--configfile", help="the config the results were made with (rule graph)")
    parser.add_argument("--site", help="the site to show (default: the only one assessed)")
    args = parser.parse_args(argv)
    for path in make_figures(args.results, args.out, args.workflow, args.configfile, args.site):
        print(f"{path} ({path.stat().st_size // 1000} kB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
