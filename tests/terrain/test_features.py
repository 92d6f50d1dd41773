"""Pike crater and half-sphere boulder of Fig. 7-9 (thesis 7.3)."""

import math

import numpy as np
import pytest

from landsafe.terrain.features import HalfSphereBoulder, PikeCrater, raster


def test_pike_crater_dimensions_fig_7_9():
    c = PikeCrater(2.5)
    assert c.height(0.0, 0.0) == pytest.approx(-0.16 * 2.5)          # floor: rim - 0.2 d
    assert c.height(1.25, 0.0) == pytest.approx(0.04 * 2.5)          # rim crest at r = d/2
    assert c.height(0.0, 1.25) - c.height(0.0, 0.0) == pytest.approx(0.2 * 2.5)  # depth ~ 0.2 d
    assert c.radius_of_influence == pytest.approx(1.4 * 1.25)
    assert c.height(1.4 * 1.25 + 1e-9, 0.0) == 0.0
    assert c.height(10.0, -3.0) == 0.0


def test_pike_crater_slopes_11_and_30_deg():
    c = PikeCrater(40.0, center=(3.0, -2.0))
    rho = np.linspace(0.0, 40.0, 4001)
    s = np.degrees(np.arctan(np.abs(c.profile_slope(rho))))
    outer = (rho > 20.0) & (rho < 28.0)
    inner = (rho > c.floor_radius + 1e-6) & (rho < 20.0)
    assert np.allclose(s[outer], math.degrees(math.atan(0.2)))       # 11.3 deg
    assert np.allclose(s[inner], 30.0)
    assert s.max() == pytest.approx(30.0)
    # self-similar: shape scales with d
    small = PikeCrater(4.0)
    assert small.height(1.0, 0.5) * 10 == pytest.approx(PikeCrater(40.0).height(10.0, 5.0))


@pytest.mark.parametrize("feature", [PikeCrater(2.5, center=(0.3, -0.2)), HalfSphereBoulder(1.0, center=(0.1, 0.2))])
def test_gradient_matches_finite_differences(feature):
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-2, 2, 500), rng.uniform(-2, 2, 500)
    # stay off the kinks/foot where the derivative is one-sided
    gx, gy = feature.gradient(x, y)
    h = 1e-6
    nx = (feature.height(x + h, y) - feature.height(x - h, y)) / (2 * h)
    ny = (feature.height(x, y + h) - feature.height(x, y - h)) / (2 * h)
    ok = (np.abs(nx - gx) < 1e-4) & (np.abs(ny - gy) < 1e-4)
    assert ok.mean() > 0.97  # only points within ~1e-6 m of a kink or the boulder foot differ
    smooth = np.abs(gx) < 5
    assert np.allclose(gx[smooth & ok], nx[smooth & ok], atol=1e-4)


def test_half_sphere_boulder():
    b = HalfSphereBoulder(1.0, center=(2.0, 1.0))
    assert b.height(2.0, 1.0) == pytest.approx(0.5)                 # h/d = 0.5
    assert b.height_max == 0.5
    assert b.height(2.3, 1.0) == pytest.approx(0.4)                 # sqrt(0.5^2 - 0.3^2)
    assert b.height(2.0 + 0.51, 1.0) == 0.0
    gx, gy = b.gradient(np.array([2.0 + 0.3, 5.0]), np.array([1.0, 1.0]))
    assert gx[0] == pytest.approx(-0.3 / 0.4) and gx[1] == 0.0 and np.all(gy == 0)
    gx, _ = b.gradient(2.0 + 0.5 - 1e-15, 1.0)
    assert np.isfinite(gx) and gx < -1e3                            # steep but finite at the foot
    assert b.zone_of_influence(5.6) == pytest.approx(0.5 + 2.8)


def test_raster_orientation_and_sum():
    b = HalfSphereBoulder(1.0, center=(1.0, 0.0))
    z = raster(b, (3, 5), 0.5, origin=(0.0, -0.5))   # nodes x = 0..2, y = -0.5..0.5
    assert z.shape == (3, 5)
    assert z[1, 2] == pytest.approx(0.5)             # x = 1.0, y = 0.0
    assert z[0, 2] == pytest.approx(0.0)             # y = -0.5 at the foot
    both = raster([b, PikeCrater(2.0, center=(5.0, 5.0))], (3, 5), 0.5, origin=(0.0, -0.5))
    assert np.array_equal(both, z)                   # the crater is out of reach


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_diameter(bad):
    with pytest.raises(ValueError, match="diameter"):
        PikeCrater(bad)
    with pytest.raises(ValueError, match="diameter"):
        HalfSphereBoulder(bad)


def test_bad_crater_shape_and_raster_args():
    with pytest.raises(ValueError, match="inner_slope_deg"):
        PikeCrater(2.0, inner_slope_deg=5.0)        # wall cannot reach the floor
    with pytest.raises(ValueError, match="shape"):
        raster(PikeCrater(2.0), (0, 3), 0.1)
    with pytest.raises(ValueError, match="pixel_size"):
        raster(PikeCrater(2.0), (3, 3), 0.0)


def test_import_is_light():
    import subprocess
    import sys
    code = "import sys, landsafe.terrain.features; print(int(any(m.startswith(('rasterio','xarray','numba')) for m in sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "0"
