"""Loading a lander spec file: validation (``landsafe.lander.spec``) plus the load-limiter design
rule (``landsafe.lander.leg_statics``), which builds on the validated spec; this module sits
above both so that neither imports the other's caller.
"""

from __future__ import annotations

from pathlib import Path

from landsafe.lander.leg_statics import check_load_limiter_rule
from landsafe.lander.spec import LanderSpec, read_lander_spec


def load_lander_spec(path: str | Path) -> LanderSpec:
    """Read and validate a lander spec YAML file and check its load-limiter design rule.

    Raises ValueError naming the file and the offending key path on a missing file, bad YAML
    or a schema violation. Warns (``LoadLimiterWarning``, naming the ratio) when the spec breaks
    the load-limiter design rule of ``landsafe.lander.leg_statics``.
    """
    spec = read_lander_spec(path)
    check_load_limiter_rule(spec, str(path))
    return spec
