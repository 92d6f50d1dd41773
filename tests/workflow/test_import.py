"""`import landsafe` works in a notebook: no Snakemake (and no Drake) pulled in."""

import subprocess
import sys


def test_landsafe_imports_without_snakemake():
    code = ("import sys, landsafe, landsafe.config, landsafe.io, landsafe.stats, landsafe.terrain, "
            "landsafe.dispersion, landsafe.assessment, landsafe.campaigns, landsafe.lander; "
            "bad = [m for m in ('snakemake', 'pydrake') if m in sys.modules]; "
            "assert not bad, bad; print(landsafe.__version__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
