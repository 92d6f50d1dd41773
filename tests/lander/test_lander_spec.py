"""Lander spec files and their validation (landsafe.lander.spec)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from landsafe.lander import leg_points, load_lander_spec, secondary_strut_length

LANDERS = Path(__file__).resolve().parents[2] / "config" / "landers"
FILES = sorted(LANDERS.glob("*.yaml"))


def test_required_variants_exist():
    specs = {p.stem: load_lander_spec(p) for p in FILES}
    assert {"lem4c", "rll", "lem3c", "lem4it"} <= set(specs)
    assert specs["lem3c"].n_legs == 3
    assert specs["lem4it"].kinematics == "inverted_tripod"
    assert specs["lem4c"].kinematics == specs["rll"].kinematics == "cantilever"
    assert all(not s.engine.enabled for s in specs.values())   # eq. 3.9 off by default


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_every_spec_loads_and_is_consistent(path):
    spec = load_lander_spec(path)
    legs = leg_points(spec)
    assert len(legs) == spec.n_legs
    assert spec.ground_clearance > 0
    # tubes overlap over the strut: the piston stays guided
    assert spec.leg.upper_tube.length + spec.leg.lower_tube.length > spec.strut_length
    # the lower tube fits inside the upper one (prismatic joint)
    assert spec.leg.lower_tube.outer_radius <= spec.leg.upper_tube.inner_radius
    # all secondary struts have the same length (symmetric legs)
    lengths = {round(((a[0] - j[0]) ** 2 + (a[1] - j[1]) ** 2 + (a[2] - j[2]) ** 2) ** 0.5, 9)
               for leg in legs for a in leg.secondary_attachments for j in [leg.junction]}
    assert len(lengths) == 1 and lengths.pop() == pytest.approx(secondary_strut_length(spec))


def test_lem_absorbers_and_limits_from_tables_3_2_3_3():
    spec = load_lander_spec(LANDERS / "lem4c.yaml")
    assert [s.limit_force for s in spec.primary_absorber.stages] == [3700.0, 6900.0, 10900.0]
    assert spec.primary_absorber.stiffness == 1.91e6
    assert spec.secondary_absorber.stiffness == 350e3   # "350 N/m" read as 350 kN/m
    assert (spec.limits.primary_stroke, spec.limits.secondary_tension,
            spec.limits.secondary_compression) == (0.231, 0.030, 0.070)
    assert spec.leg.footpad.radius == 0.15
    assert spec.primary_absorber.friction == 0.35       # eq. 3.8


def _write(tmp_path, data):
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


def test_errors_name_the_file_and_the_key(tmp_path):
    data = yaml.safe_load((LANDERS / "lem4c.yaml").read_text())
    data["leg"]["footpad"]["radius"] = -0.1
    p = _write(tmp_path, data)
    with pytest.raises(ValueError, match=r"bad\.yaml.*leg\.footpad\.radius.*-0\.1"):
        load_lander_spec(p)
    data = yaml.safe_load((LANDERS / "lem4c.yaml").read_text())
    data["limits"]["primary_strok"] = 0.2
    with pytest.raises(ValueError, match=r"limits\.primary_strok"):
        load_lander_spec(_write(tmp_path, data))
    data = yaml.safe_load((LANDERS / "lem4c.yaml").read_text())
    data["primary_absorber"]["stages"].reverse()
    with pytest.raises(ValueError, match="increasing limit_force"):
        load_lander_spec(_write(tmp_path, data))
    with pytest.raises(ValueError, match="nowhere.yaml"):
        load_lander_spec(tmp_path / "nowhere.yaml")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    with pytest.raises(ValueError, match="list.yaml.*mapping"):
        load_lander_spec(tmp_path / "list.yaml")


def test_geometry_errors(tmp_path):
    data = yaml.safe_load((LANDERS / "lem4c.yaml").read_text())
    data["leg"]["upper_tube"]["length"] = 0.5
    with pytest.raises(ValueError, match="overlap"):
        load_lander_spec(_write(tmp_path, data))
    data = yaml.safe_load((LANDERS / "lem4c.yaml").read_text())
    data["belly"]["height"] = -0.9
    with pytest.raises(ValueError, match="belly.height"):
        load_lander_spec(_write(tmp_path, data))


def test_cli_prints_the_comparison_with_the_reference_table(capsys):
    from landsafe.lander.__main__ import main

    assert main([str(LANDERS / "lem4c.yaml")]) == 0
    out = capsys.readouterr().out
    assert "Table 5-1" in out and "310.850" in out and "-0.02 %" in out
    assert main([]) == 2
    capsys.readouterr()
    assert main(["--schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["$defs"]["Limits"]["properties"]["primary_stroke"]["unit"] == "m"


def _edit(key: str, value):
    """lem4c.yaml with the dotted ``key`` set to ``value``."""
    data = yaml.safe_load((LANDERS / "lem4c.yaml").read_text())
    *path, last = key.split(".")
    node = data
    for part in path:
        node = node[int(part)] if part.isdigit() else node[part]
    node[last] = value
    return data


# (edited key, value, the message: it names the keys and the values)
BAD_SPECS = [
    # radii: the example, a lower tube wall turned inside out
    ("leg.lower_tube.inner_radius", 0.045,
     r"leg\.lower_tube: .*inner_radius 0\.045 m must be below outer_radius 0\.034 m"),
    ("leg.upper_tube.inner_radius", 0.04, r"leg\.upper_tube: .*inner_radius 0\.04 m must be below outer_radius 0\.04 m"),
    ("leg.secondary_tube.inner_radius", 0.02,
     r"leg\.secondary_tube: .*inner_radius 0\.02 m must be below outer_radius 0\.017 m"),
    # the lower tube must slide inside the upper one (upper inner radius 0.035 m)
    ("leg.lower_tube.outer_radius", 0.037,
     r"leg\.lower_tube\.outer_radius 0\.037 m exceeds leg\.upper_tube\.inner_radius 0\.035 m"),
    # tube overlap against the stroke (strut 1.4457 m, limits.primary_stroke 0.231 m)
    ("leg.lower_tube.length", 1.3,
     r"leg\.lower_tube\.length 1\.3 m leaves 0\.1457 m .* less than limits\.primary_stroke 0\.231 m"),
    ("leg.upper_tube.length", 1.3,
     r"leg\.upper_tube\.length 1\.3 m exceeds the strut length at full stroke 1\.2147 m"),
    ("leg.junction_distance", 0.9, r"leg\.junction_distance 0\.9 m exceeds leg\.upper_tube\.length 0\.84 m"),
    # stage strokes and forces
    ("limits.primary_stroke", 0.3,
     r"limits\.primary_stroke 0\.3 m exceeds .* primary_absorber\.stages\[\*\]\.stroke = 0\.231 m"),
    ("primary_absorber.stages.1.limit_force", 3000.0,
     r"primary_absorber: .*increasing limit_force.*\[3700\.0, 3000\.0, 10900\.0\] N"),
    ("primary_absorber.stages.2.stroke", 0.0, r"primary_absorber\.stages\.2\.stroke: .*greater than 0"),
    # limits positive
    ("limits.primary_stroke", 0.0, r"limits\.primary_stroke: .*greater than 0"),
    ("limits.secondary_tension", -0.01, r"limits\.secondary_tension: .*greater than 0"),
    ("limits.secondary_compression", 0.0, r"limits\.secondary_compression: .*greater than 0"),
    ("engine.thrust", -100.0, r"engine\.thrust: .*greater than 0"),
]


@pytest.mark.parametrize("key, value, message", BAD_SPECS, ids=[f"{k}={v}" for k, v, _ in BAD_SPECS])
def test_a_bad_spec_is_refused_by_name(tmp_path, key, value, message):
    with pytest.raises(ValueError, match=message):
        load_lander_spec(_write(tmp_path, _edit(key, value)))


def test_the_junction_of_an_inverted_tripod_is_on_the_lower_tube(tmp_path):
    data = yaml.safe_load((LANDERS / "lem4it.yaml").read_text())
    data["leg"]["junction_distance"] = 0.85        # < upper tube (0.84 m)? no: > lower tube 0.83 m
    with pytest.raises(ValueError, match=r"leg\.junction_distance 0\.85 m exceeds leg\.lower_tube\.length 0\.83 m"):
        load_lander_spec(_write(tmp_path, data))


def test_the_limits_at_their_bounds_load(tmp_path):
    """Each check is a bound, not a margin: the shipped landers sit on two of them (the RLL's
    tubes are flush, r_lower = R_upper = 0.035 m; LEM-4C's stroke limit is its three stages)."""
    rll = load_lander_spec(LANDERS / "rll.yaml")
    assert rll.leg.lower_tube.outer_radius == rll.leg.upper_tube.inner_radius
    lem = load_lander_spec(LANDERS / "lem4c.yaml")
    assert lem.limits.primary_stroke == pytest.approx(lem.primary_absorber.total_stroke)
    load_lander_spec(_write(tmp_path, _edit("leg.lower_tube.inner_radius", 0.0)))   # a solid rod is a tube too
