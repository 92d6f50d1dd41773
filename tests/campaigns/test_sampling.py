"""The sampling shell (6.2, 6.2.1): uniform, deterministic per (seed, case, i), eq. 6.11 warning."""

import logging

import numpy as np
import pytest
from scipy import stats

from landsafe.campaigns.config import SamplingConfig
from landsafe.campaigns.sampling import (CONDITIONS, check_sample_count, n_dimensions, n_shards, ranges_si,
                                         sample_conditions, shard_indices, stable_hash)

RANGES = ranges_si(SamplingConfig(proposal="shell").ranges)  # the thesis's shell, Table 6-1


def test_table_6_1_ranges_in_si():
    assert RANGES["v_vertical"] == (1.0, 3.0) and RANGES["v_horizontal"] == (0.0, 1.5)
    assert RANGES["roll"] == pytest.approx((-np.pi, np.pi))
    assert RANGES["pitch"] == pytest.approx((-np.radians(5), np.radians(5)))


def test_sample_is_a_pure_function_of_seed_case_index():
    a = sample_conditions(1, "RLL-S15-C40-R-L", range(0, 20), RANGES, 2.0)
    b = sample_conditions(1, "RLL-S15-C40-R-L", [13, 5], RANGES, 2.0)
    for k in a:
        assert b[k][0] == a[k][13] and b[k][1] == a[k][5]
    other_case = sample_conditions(1, "RLL-S20-C40-R-L", [5], RANGES, 2.0)
    other_seed = sample_conditions(2, "RLL-S15-C40-R-L", [5], RANGES, 2.0)
    assert other_case["v_vertical"][0] != a["v_vertical"][5] != other_seed["v_vertical"][0]
    assert stable_hash("RLL-S15-C40-R-L") == stable_hash("RLL-S15-C40-R-L") != stable_hash("RLL-S15-C40-R-E")


def test_conditions_are_uniform_over_their_ranges_and_positions_over_the_disc():
    s = sample_conditions(7, "LEM-4C-S00-B05-R-L", range(2000), RANGES, position_radius=1.5)
    for k in CONDITIONS:
        lo, hi = RANGES[k]
        assert lo <= s[k].min() and s[k].max() <= hi
        assert stats.kstest(s[k], stats.uniform(lo, hi - lo).cdf).pvalue > 1e-3
    r = np.hypot(s["x_offset"], s["y_offset"])
    assert r.max() <= 1.5
    # uniform in area: P(r <= rho) = (rho / R)^2
    assert stats.kstest((r / 1.5) ** 2, "uniform").pvalue > 1e-3
    # isotropic: the polar angle is uniform on (-pi, pi] and independent of the radius
    angle = np.arctan2(s["y_offset"], s["x_offset"])
    assert stats.kstest(angle, stats.uniform(-np.pi, 2 * np.pi).cdf).pvalue > 1e-3
    assert abs(stats.spearmanr(r, angle).statistic) < 0.1
    flat = sample_conditions(7, "LEM-4C-S00-B05-R-L", range(5), RANGES)
    assert np.all(flat["x_offset"] == 0) and np.array_equal(flat["v_vertical"], s["v_vertical"][:5])


def test_eq_6_11_warning(caplog):
    with caplog.at_level(logging.WARNING, logger="landsafe"):
        assert check_sample_count(300, n_dimensions(False))            # 300 >= 4 * 64
        assert not check_sample_count(300, n_dimensions(True), case_id="X")  # 300 < 4 * 256
    assert "eq. 6.11" in caplog.text and "X" in caplog.text


def test_shards_partition_the_samples():
    assert n_shards(300, 50) == 6 and n_shards(10, 7) == 2
    assert list(shard_indices(10, 7, 1)) == [7, 8, 9]
    covered = [i for s in range(n_shards(23, 5)) for i in shard_indices(23, 5, s)]
    assert covered == list(range(23))
    with pytest.raises(ValueError, match="out of range"):
        shard_indices(10, 7, 2)


def test_the_sample_stream_is_pinned():
    """Every campaign's samples derive from these values: a change here changes every result
    on record (seed 1, RLL-S15-C40-R-L, sample 0, SI)."""
    assert stable_hash("RLL-S15-C40-R-L") == 16231317198366339407
    s = sample_conditions(1, "RLL-S15-C40-R-L", [0], RANGES, 2.0)
    assert s["v_vertical"][0] == pytest.approx(1.2621395829319373, rel=1e-15)
    assert s["yaw"][0] == pytest.approx(0.07574142196947999, rel=1e-15)
    assert (s["x_offset"][0], s["y_offset"][0]) == pytest.approx((0.7528824547722397, -0.9793548646548378), rel=1e-15)


def test_bad_seed_index_or_radius_is_named():
    assert sample_conditions(0, "X", [0], RANGES)["v_vertical"].size == 1  # seed 0 is a seed
    for seed, index in ((-1, 0), (0, -1)):
        with pytest.raises(ValueError, match=f"seed={seed}, index={index}"):
            sample_conditions(seed, "X", [index], RANGES)
    for radius in (-0.5, float("inf"), float("nan")):
        with pytest.raises(ValueError, match="position_radius"):
            sample_conditions(1, "X", [0], RANGES, radius)
