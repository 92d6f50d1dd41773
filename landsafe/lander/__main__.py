"""Print the mass properties of lander spec files and compare them with their reference table.

Usage: ``python -m landsafe.lander config/landers/lem4c.yaml [more.yaml ...]``
       ``python -m landsafe.lander --schema``  (JSON Schema of a spec file, with units)
"""

from __future__ import annotations

import json
import sys

from landsafe.lander.mass_properties import mass_properties
from landsafe.lander.spec import LanderSpec
from landsafe.lander.spec_file import load_lander_spec


def _rows(spec):
    mp = mass_properties(spec)
    ref = spec.reference
    com = mp.com[0] if ref is None or ref.com_reference == "baseplate" else mp.com_height
    values = [("mass", "kg", mp.mass, ref and ref.mass),
              ("I_xx", "kg m2", mp.inertia[0, 0], ref and ref.inertia[0]),
              ("I_yy", "kg m2", mp.inertia[1, 1], ref and ref.inertia[1]),
              ("I_zz", "kg m2", mp.inertia[2, 2], ref and ref.inertia[2]),
              ("COM (" + (ref.com_reference if ref else "baseplate") + ")", "m", com, ref and ref.com_height),
              ("h_COM above ground", "m", mp.com_height, None),
              ("ground clearance", "m", mp.ground_clearance, ref and ref.ground_clearance),
              ("footprint diameter", "m", mp.footprint_diameter, ref and ref.footprint_diameter)]
    for name, unit, ours, theirs in values:
        dev = "" if not theirs else f"{100.0 * (ours / theirs - 1.0):+7.2f} %"
        ref_txt = "" if not theirs else f"{theirs:10.3f}"
        yield f"  {name:22s} {unit:6s} {ours:10.3f} {ref_txt:>10s} {dev}"


def main(argv: list[str]) -> int:
    if not argv:
        print(__doc__.strip().split("\n", 2)[-1], file=sys.stderr)
        return 2
    if argv == ["--schema"]:
        print(json.dumps(LanderSpec.model_json_schema(), indent=1))
        return 0
    for path in argv:
        spec = load_lander_spec(path)
        source = spec.reference.source if spec.reference else "no reference"
        print(f"{spec.name} ({path}; {spec.n_legs} legs, {spec.kinematics}) vs {source}")
        print(f"  {'property':22s} {'unit':6s} {'model':>10s} {'reference':>10s} deviation")
        for row in _rows(spec):
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
