"""Sampling ranges in SI and the eq. 6.11 sample count, called inside the tests (not at import)."""

from __future__ import annotations

import math

import pytest

from landsafe.campaigns.config import SamplingConfig, SamplingRanges
from landsafe.campaigns.sampling import CONDITIONS, check_sample_count, n_dimensions, ranges_si

DEG = math.pi / 180.0


@pytest.mark.parametrize("as_model", [True, False])
def test_ranges_si_converts_angles_only(as_model):
    cfg = {"v_vertical": (0.5, 3.5), "v_horizontal": (0.25, 2.0), "azimuth": (-90.0, 45.0),
           "roll": (-30.0, 60.0), "pitch": (-4.0, 2.0), "yaw": (-8.0, 10.0)}
    ranges = ranges_si(SamplingRanges(**cfg) if as_model else cfg)
    assert list(ranges) == list(CONDITIONS)
    for name, (lo, hi) in cfg.items():
        scale = 1.0 if name.startswith("v_") else DEG
        assert ranges[name] == pytest.approx((lo * scale, hi * scale), rel=1e-15), name
        assert all(type(v) is float for v in ranges[name])
    assert ranges_si(SamplingConfig(proposal="shell").ranges)["yaw"] == pytest.approx((-5 * DEG, 5 * DEG))
    assert ranges_si(SamplingConfig().ranges)["yaw"] == pytest.approx((-7.5 * DEG, 7.5 * DEG))   # mixture box


def test_eq_6_11_count_boundary():
    assert n_dimensions(False) == 6 and n_dimensions(True) == 8
    assert check_sample_count(256, 6) and not check_sample_count(255, 6)        # 4 * 2^6 = 256
    assert check_sample_count(128, 6, factor=2.0) and not check_sample_count(127, 6, factor=2.0)
    assert check_sample_count(1024, 8) and not check_sample_count(1023, 8)


def test_eq_6_11_warning_names_the_case_and_the_counts(caplog):
    with caplog.at_level("WARNING", logger="landsafe"):
        check_sample_count(100, 6, case_id="RLL-S10-F-R-L")
        check_sample_count(100, 8)
    assert [r.getMessage() for r in caplog.records] == [
        "case RLL-S10-F-R-L: n = 100 samples for k = 6 sampled dimensions; eq. 6.11 asks n >> 2^k = 64 (read as n >= 256)",
        "case ?: n = 100 samples for k = 8 sampled dimensions; eq. 6.11 asks n >> 2^k = 256 (read as n >= 1024)"]


def test_shard_count_boundaries():
    from landsafe.campaigns.sampling import n_shards

    assert n_shards(1, 1) == 1 and n_shards(5, 1) == 5 and n_shards(5, 2) == 3 and n_shards(4, 2) == 2
    for n, size in ((0, 5), (5, 0), (-1, 5), (5, -1)):
        with pytest.raises(ValueError, match=f"got {n}, {size}"):
            n_shards(n, size)
