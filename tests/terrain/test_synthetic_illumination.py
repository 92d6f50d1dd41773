"""The synthetic south-polar site, the shadow / incidence map, the hillshade, the site config."""

import math

import numpy as np
import pytest
from rasterio.crs import CRS

from landsafe.terrain.config import SiteConfig, SyntheticSiteConfig, TerrainConfig
from landsafe.terrain.dem import QUALITY_INTERPOLATED, QUALITY_MATCHED, QUALITY_NODATA
from landsafe.terrain.illumination import ILLUMINATION_SHADOW, cast_shadow, hillshade, illumination_map
from landsafe.terrain.synthetic import (boulder_population, crater_population, generate_site, golombek_rapp_q,
                                        polar_stereographic_xy)

SMALL = dict(size=600.0, crater_max_diameter=120.0, seed=5)


def test_synthetic_site_deterministic_and_georeferenced():
    cfg = SyntheticSiteConfig(**SMALL)
    a, b = generate_site(cfg), generate_site(cfg)
    assert a.shape == (300, 300)
    assert np.array_equal(a.values, b.values, equal_nan=True)
    assert not np.array_equal(a.values, generate_site(SyntheticSiteConfig(**{**SMALL, "seed": 6})).values, equal_nan=True)
    crs, wkt = a.rio.crs, a.rio.crs.to_wkt()
    assert crs.to_epsg() is None and "Polar_Stereographic" in wkt and "1737400" in wkt
    x, y = polar_stereographic_xy(cfg.center_lat, cfg.center_lon)
    t = a.rio.transform()
    assert abs(t.c + 300.0 - x) <= 2.0 and abs(t.f - 300.0 - y) <= 2.0   # centred on CR (Table 8-3)
    q = a.quality.values
    assert set(np.unique(q)) <= {QUALITY_NODATA, QUALITY_INTERPOLATED, QUALITY_MATCHED}
    assert np.array_equal(np.isnan(a.values), q == QUALITY_NODATA)
    assert a.attrs["n_craters"] > 100 and a.attrs["n_boulders"] >= 0


def test_polar_stereographic_matches_proj():
    from rasterio.warp import transform

    from landsafe.terrain.synthetic import SOUTH_POLAR_STEREOGRAPHIC_WKT
    geo = CRS.from_wkt('GEOGCS["Moon",DATUM["D_Moon",SPHEROID["Moon",1737400,0]],PRIMEM["Reference_Meridian",0],'
                       'UNIT["degree",0.0174532925199433]]')
    xs, ys = transform(geo, CRS.from_wkt(SOUTH_POLAR_STEREOGRAPHIC_WKT), [-137.2911, 30.0], [-89.444, -85.0])
    for (lon, lat), x, y in zip([(-137.2911, -89.444), (30.0, -85.0)], xs, ys):
        assert polar_stereographic_xy(lat, lon) == pytest.approx((x, y), abs=1e-6)


def test_populations_follow_their_models():
    cfg = SyntheticSiteConfig()
    rng = np.random.default_rng(0)
    d, fresh, factor = crater_population(cfg, 1e8, rng)
    # cumulative count above 2 D_min follows D^-2 of the equilibrium SFD: N(>=2 D0) / N(>=D0) = 1/4
    assert (d >= 2 * cfg.crater_min_diameter).mean() == pytest.approx(0.25, abs=0.01)
    expected = cfg.crater_saturation * 10 ** -1.1 * 1e8 * (cfg.crater_min_diameter ** -2 - cfg.crater_max_diameter ** -2)
    assert d.size == pytest.approx(expected, rel=0.02)
    assert fresh.mean() == pytest.approx(cfg.fresh_fraction, abs=0.01) and np.all(factor[fresh] == 1.0)
    b = boulder_population(cfg, 1e7, rng)
    k, q = cfg.rock_abundance, golombek_rapp_q(cfg.rock_abundance)
    # fractional area of rocks >= D_min equals F_k(D_min) - F_k(D_max) of Golombek & Rapp 1997
    area = (math.pi / 4 * b ** 2).sum() / 1e7
    assert area == pytest.approx(k * (math.exp(-q * cfg.boulder_min_diameter) - math.exp(-q * cfg.boulder_max_diameter)), rel=0.15)


def test_cast_shadow_of_a_pillar():
    z = np.zeros((41, 41))
    z[20, 20] = 10.0                                    # 10 m pillar, 1 m pixels
    s = cast_shadow(z, 1.0, 90.0, 45.0)                 # sun in the east at 45 deg
    assert s[20, :20].sum() == 10 and s[20, 10:20].all() and not s[20, 21:].any()   # 10 m to the west
    s = cast_shadow(z, 1.0, 0.0, math.degrees(math.atan(0.5)))   # north sun, tan e = 0.5 -> 20 m south
    assert s[21:41, 20].all() and not s[:20, 20].any()
    assert not cast_shadow(z, 1.0, 90.0, 89.0).any()


def test_illumination_and_hillshade_codes():
    z = np.full((20, 20), 5.0)
    z[0, 0] = np.nan
    il = illumination_map(z, 2.0, 143.3, 30.0)
    assert il.dtype == np.uint8 and il[0, 0] == ILLUMINATION_SHADOW      # no height: not known to be lit
    assert il[10, 10] == 1 + round(254 * math.sin(math.radians(30.0)))   # flat: cos i = sin e
    assert illumination_map(z, 2.0, 143.3, 90.0)[10, 10] == 255          # sun at the zenith
    assert (illumination_map(z, 2.0, 143.3, -1.0)[1:, 1:] == ILLUMINATION_SHADOW).all()
    hs = hillshade(z, 2.0)
    assert hs[0, 0] == 0 and hs[10, 10] == 1 + round(254 * math.sin(math.radians(45.0)))


def test_site_config_validation():
    with pytest.raises(ValueError, match="exactly one"):
        SiteConfig()
    with pytest.raises(ValueError, match="exactly one"):
        SiteConfig(dtm="a.tif", synthetic={})
    with pytest.raises(ValueError, match="belong to a `dtm` site"):
        SiteConfig(synthetic={}, quality="q.tif")
    assert SiteConfig(synthetic={}).synthetic.size == 5000.0
    assert SiteConfig(dtm="dem.tif").sun_azimuth == 143.3
    with pytest.raises(ValueError):
        SyntheticSiteConfig(crater_min_diameter=10.0, crater_max_diameter=5.0)
    assert TerrainConfig().outlier_threshold == 1.0 and TerrainConfig().lander == "RLL"
