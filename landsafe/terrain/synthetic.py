"""The embedded default landing site: a synthetic lunar south-polar landing-zone DTM.

Stands in for the thesis's "Connecting Ridge" NAC DTM (7.1, 8.1: 5 x 5 km^2 at 2 m/px, a
north-south ridge, voids where permanent shadow left no stereo match), which is not public.
Every ingredient is a published model; the composition and all parameter values are ours
(``SyntheticSiteConfig``, docs/terrain.md). Heights are relative to the 1737.4 km sphere.

1. Regional relief: a trend plane plus a meandering north-south ridge of Gaussian cross-section.
2. Craters: diameters from the lunar *equilibrium* cumulative size-frequency distribution
   N(>=D) = a D^-b per m^2 with a = 10^-1.1, b = 2 (Trask 1966, Ranger VIII/IX; the same
   equilibrium level as Gault 1970), times a saturation factor; uniform random centres. A
   fraction are fresh Pike craters (Fig. 7-9, :class:`~landsafe.terrain.features.PikeCrater`),
   the rest degraded: the same profile with depth, rim and wall slope scaled by a factor drawn
   uniformly in [f_min, 1] (infill and rim erosion, cf. the morphological classes of
   Basilevsky 1976). Craters superpose additively.
3. Boulders: the rock size-frequency model of *Golombek & Rapp 1997* (used by *Bernard &
   Golombek 2001*, cited in 7.3): cumulative fractional area F_k(D) = k exp(-q(k) D) with
   q(k) = 1.79 + 0.152 / k, hence number density n(D) = 4 k q exp(-q D) / (pi D^2) per m^2 and
   m of diameter; Poisson-distributed half-sphere boulders (Fig. 7-9) on top of the terrain.
4. Fractal small-scale roughness: fractional Brownian surface by spectral synthesis (power
   spectrum ~ (k^2 + k_c^2)^-(H+1)), scaled so that the RMS slope at a reference baseline matches
   the configured value (lunar RMS slopes at 17 m baseline, Hurst exponent 0.7-0.95:
   *Rosenburg et al. 2011*, LOLA).
5. Optional no-data holes standing in for permanent shadow: nodes cast-shadowed at every one of
   several sun azimuths at the site's highest sun elevation; connected areas above a size become
   NaN (quality 0), smaller ones stay as "interpolated" (quality 1), the rest is "image matched"
   (quality 2) -- the classes of Fig. 8-4.

Deterministic: one ``numpy.random.Generator(PCG64(seed))`` with independent child streams per
ingredient (``SeedSequence.spawn``), so changing, e.g., the boulder model leaves the craters
where they were.
"""

from __future__ import annotations

import math

import numpy as np

from landsafe.terrain.dem import QUALITY_INTERPOLATED, QUALITY_MATCHED, QUALITY_NODATA, QUALITY_MEANINGS
from landsafe.terrain.features import PikeCrater

__all__ = ["MOON_RADIUS", "SOUTH_POLAR_STEREOGRAPHIC_WKT", "polar_stereographic_xy", "generate_site", "site_grid",
           "crater_population", "boulder_population", "fractal_surface", "golombek_rapp_q"]

MOON_RADIUS = 1737400.0  # m, the reference sphere of LOLA/LROC products (IAU mean radius)
SOUTH_POLAR_STEREOGRAPHIC_WKT = (
    'PROJCS["Moon south polar stereographic (sphere R = 1737400 m)",'
    'GEOGCS["Moon (sphere R = 1737400 m)",DATUM["D_Moon",SPHEROID["Moon",1737400,0]],'
    'PRIMEM["Reference_Meridian",0],UNIT["degree",0.0174532925199433]],'
    'PROJECTION["Polar_Stereographic"],PARAMETER["latitude_of_origin",-90],'
    'PARAMETER["central_meridian",0],PARAMETER["scale_factor",1],PARAMETER["false_easting",0],'
    'PARAMETER["false_northing",0],UNIT["metre",1]]'
)


def polar_stereographic_xy(lat_deg: float, lon_deg: float, radius: float = MOON_RADIUS) -> tuple[float, float]:
    """(x, y) in m of the south polar stereographic projection (lat_0 = -90, lon_0 = 0, k_0 = 1)."""
    rho = 2.0 * radius * math.tan(math.pi / 4 + math.radians(lat_deg) / 2)
    lam = math.radians(lon_deg)
    return rho * math.sin(lam), rho * math.cos(lam)


def golombek_rapp_q(k: float) -> float:
    """q(k) = 1.79 + 0.152 / k (1/m) of the Golombek & Rapp 1997 rock model."""
    return 1.79 + 0.152 / k


def fractal_surface(shape: tuple[int, int], pixel_size: float, hurst: float, corner_wavelength: float,
                    rms_slope_deg: float, baseline: float, rng: np.random.Generator) -> np.ndarray:
    """Zero-mean fBm surface whose RMS slope over ``baseline`` (m) is ``rms_slope_deg``."""
    rows, cols = shape
    ky = np.fft.fftfreq(rows, d=pixel_size)
    kx = np.fft.rfftfreq(cols, d=pixel_size)
    k2 = ky[:, None] ** 2 + kx[None, :] ** 2
    amplitude = (k2 + (1.0 / corner_wavelength) ** 2) ** (-(hurst + 1.0) / 2.0)
    amplitude[0, 0] = 0.0
    noise = rng.standard_normal((rows, cols // 2 + 1)) + 1j * rng.standard_normal((rows, cols // 2 + 1))
    z = np.fft.irfft2(noise * amplitude, s=(rows, cols))
    lag = max(1, int(round(baseline / pixel_size)))
    dz = np.concatenate([(z[:, lag:] - z[:, :-lag]).ravel(), (z[lag:, :] - z[:-lag, :]).ravel()])
    rms = math.sqrt(float(np.mean(dz * dz))) / (lag * pixel_size)
    if rms_slope_deg == 0.0 or rms == 0.0:
        return np.zeros(shape)
    return z * (math.tan(math.radians(rms_slope_deg)) / rms)


def crater_population(cfg, area: float, rng: np.random.Generator):
    """Diameters (m), fresh flags and depth factors drawn from the truncated power-law SFD."""
    b = cfg.crater_exponent
    d0, d1 = cfg.crater_min_diameter, cfg.crater_max_diameter
    expected = cfg.crater_saturation * cfg.crater_density * area * (d0 ** -b - d1 ** -b)
    count = int(rng.poisson(expected))
    u = rng.random(count)
    diameters = (d0 ** -b - u * (d0 ** -b - d1 ** -b)) ** (-1.0 / b)
    fresh = rng.random(count) < cfg.fresh_fraction
    factor = np.where(fresh, 1.0, rng.uniform(cfg.degraded_min_depth_fraction, 1.0, count))
    return diameters, fresh, factor


def boulder_population(cfg, area: float, rng: np.random.Generator):
    """Boulder diameters (m) from the Golombek & Rapp 1997 number density on [D_min, D_max]."""
    k = cfg.rock_abundance
    q = golombek_rapp_q(k)
    d = np.linspace(cfg.boulder_min_diameter, cfg.boulder_max_diameter, 4001)
    density = 4.0 * k * q * np.exp(-q * d) / (math.pi * d * d)             # per m^2 per m
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(d))])
    count = int(rng.poisson(cum[-1] * area))
    return np.interp(rng.random(count) * cum[-1], cum, d)


def _disc_window(shape, x0, y0, p, cx, cy, reach):
    """The window of the grid (west edge ``x0``, north edge ``y0``, pixel ``p``) that a disc of
    radius ``reach`` about (cx, cy) can touch, and the window's pixel-centre x and y; None off the grid."""
    rows, cols = shape
    j0, j1 = max(int((cx - reach - x0) / p), 0), min(int((cx + reach - x0) / p) + 2, cols)
    i0, i1 = max(int((y0 - cy - reach) / p), 0), min(int((y0 - cy + reach) / p) + 2, rows)
    if j1 <= j0 or i1 <= i0:
        return None
    return (slice(i0, i1), slice(j0, j1)), x0 + p * (np.arange(j0, j1) + 0.5), y0 - p * (np.arange(i0, i1) + 0.5)


def _stamp_craters(z, x0, y0, p, centers, diameters, factors):
    for (cx, cy), dia, f in zip(centers, diameters, factors):
        crater = PikeCrater(dia, (cx, cy), depth_ratio=0.2 * f, rim_ratio=0.04 * f,
                            inner_slope_deg=math.degrees(math.atan(f * math.tan(math.radians(30.0)))))
        window = _disc_window(z.shape, x0, y0, p, cx, cy, crater.radius_of_influence)
        if window is not None:
            win, xs, ys = window
            z[win] += crater.profile(np.hypot(xs[None, :] - cx, ys[:, None] - cy))


def _stamp_boulders(z, x0, y0, p, centers, diameters):
    for (cx, cy), dia in zip(centers, diameters):
        a = 0.5 * dia
        window = _disc_window(z.shape, x0, y0, p, cx, cy, a)
        if window is not None:
            win, xs, ys = window
            r2 = (xs[None, :] - cx) ** 2 + (ys[:, None] - cy) ** 2
            # the boulder rests on the local surface: its base sits at the surface height under its centre
            z[win] = np.maximum(z[win], z[win].mean() + np.sqrt(np.maximum(a * a - r2, 0.0)))


def permanent_shadow(z: np.ndarray, pixel_size: float, sun_elevation_deg: float, n_azimuths: int) -> np.ndarray:
    """Nodes cast- or self-shadowed at every one of ``n_azimuths`` sun azimuths at that elevation."""
    from landsafe.terrain.illumination import cast_shadow, incidence_cosine

    always = np.ones(z.shape, dtype=bool)
    for az in np.arange(n_azimuths) * (360.0 / n_azimuths):
        dark = cast_shadow(z, pixel_size, az, sun_elevation_deg) | (incidence_cosine(z, pixel_size, az, sun_elevation_deg) <= 0)
        always &= dark
    return always


def site_grid(cfg) -> tuple[int, float, float]:
    """(pixels per edge, west edge x0, north edge y0) [m] of the synthetic site's grid, from its config alone."""
    p = float(cfg.pixel_size)
    npx = int(round(cfg.size / p))
    cx, cy = polar_stereographic_xy(cfg.center_lat, cfg.center_lon)
    x0 = math.floor((cx - 0.5 * npx * p) / p) * p   # snap the grid to whole pixels
    y0 = math.ceil((cy + 0.5 * npx * p) / p) * p    # top edge
    return npx, x0, y0


def generate_site(cfg):
    """The synthetic DTM of ``cfg`` (``SyntheticSiteConfig``) as a raster like ``read_dem``'s.

    CRS south polar stereographic (sphere R = 1737400 m); attrs ``units`` and the population
    counts; coordinate ``quality`` (Fig. 8-4 codes).
    """
    from affine import Affine

    from landsafe.raster import as_raster
    from scipy import ndimage

    p = float(cfg.pixel_size)
    npx, x0, y0 = site_grid(cfg)
    seeds = np.random.SeedSequence(cfg.seed).spawn(4)
    rng_craters, rng_boulders, rng_fractal, rng_ridge = (np.random.Generator(np.random.PCG64(s)) for s in seeds)
    xs = x0 + p * (np.arange(npx) + 0.5)
    ys = y0 - p * (np.arange(npx) + 0.5)
    ex = (xs - xs.mean())[None, :]
    ny = (ys - ys.mean())[:, None]

    # 1. regional relief: trend plane falling towards `regional_tilt_azimuth`, meandering ridge
    az = math.radians(cfg.regional_tilt_azimuth)
    z = -math.tan(math.radians(cfg.regional_tilt)) * (ex * math.sin(az) + ny * math.cos(az))
    phase = rng_ridge.uniform(0, 2 * math.pi)
    crest = 0.04 * cfg.size * np.sin(2 * math.pi * ny / (0.8 * cfg.size) + phase)
    sigma = cfg.ridge_width / (2.0 * math.sqrt(2.0 * math.log(2.0)))
    z = z + cfg.ridge_height * np.exp(-0.5 * ((ex - crest) / sigma) ** 2)

    # 4. (before craters, so that craters cut into it) fractal roughness
    z = z + fractal_surface(z.shape, p, cfg.roughness_hurst, cfg.roughness_corner_wavelength,
                            cfg.roughness_rms_slope, cfg.roughness_baseline, rng_fractal)

    # 2. craters, centres uniform over the site enlarged by the largest crater's reach
    area = (npx * p) ** 2
    diameters, fresh, factor = crater_population(cfg, area, rng_craters)
    margin = 0.7 * cfg.crater_max_diameter
    centers = np.column_stack([rng_craters.uniform(x0 - margin, x0 + npx * p + margin, diameters.size),
                               rng_craters.uniform(y0 - npx * p - margin, y0 + margin, diameters.size)])
    order = np.argsort(-diameters, kind="stable")  # big (old) first, small (young) on top
    _stamp_craters(z, x0, y0, p, centers[order], diameters[order], factor[order])

    # 3. boulders
    bd = boulder_population(cfg, area, rng_boulders)
    bc = np.column_stack([rng_boulders.uniform(x0, x0 + npx * p, bd.size), rng_boulders.uniform(y0 - npx * p, y0, bd.size)])
    _stamp_boulders(z, x0, y0, p, bc, bd)

    # 5. permanent shadow -> holes and quality
    quality = np.full(z.shape, QUALITY_MATCHED, dtype=np.uint8)
    holes = 0.0
    if cfg.nodata_holes:
        dark = permanent_shadow(z, p, cfg.shadow_sun_elevation, cfg.shadow_azimuths)
        # stereo matching fails in coherent dark areas, not in the speckle of rough flat ground
        # at grazing sun: only areas surviving a 5 x 5 opening can become voids
        labels, count = ndimage.label(ndimage.binary_opening(dark, structure=np.ones((5, 5), bool)))
        sizes = np.bincount(labels.ravel(), minlength=count + 1) * p * p
        big = sizes >= cfg.min_hole_area
        big[0] = False
        void = big[labels]
        quality[dark] = QUALITY_INTERPOLATED
        quality[void] = QUALITY_NODATA
        z[void] = np.nan
        holes = float(void.mean())

    attrs = {"pixel_size": p, "source": "landsafe.terrain.synthetic", "n_craters": int(diameters.size),
             "n_fresh_craters": int(fresh.sum()), "n_boulders": int(bd.size), "nodata_fraction": holes,
             "quality_meanings": QUALITY_MEANINGS}
    da = as_raster(z, crs_wkt=SOUTH_POLAR_STEREOGRAPHIC_WKT, transform=Affine(p, 0.0, x0, 0.0, -p, y0), units="m",
                   long_name="terrain height relative to the 1737.4 km sphere", name="height", attrs=attrs)
    return da.assign_coords(quality=(("y", "x"), quality))
