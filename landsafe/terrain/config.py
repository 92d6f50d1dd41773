"""Configuration of the landing-site characterisation (thesis ch. 7, 8.1, 9.3).

A site (``sites.<name>``) is either a user DTM (``dtm: path``, optionally with a ``quality``
raster and an 8-bit ``illumination`` image) or the embedded synthetic site (``synthetic:
{...}``, :mod:`landsafe.terrain.synthetic`). ``terrain`` holds the settings of the robust
moving-window fit of 7.2.
"""

from __future__ import annotations

from pydantic import model_validator

from landsafe.schema import StrictModel, field


class SyntheticSiteConfig(StrictModel):
    """The synthetic lunar south-polar landing site (docs/terrain.md, "Synthetic site")."""

    seed: int = field(20260101, unit="1", description="Seed of every random draw of the site (craters, boulders, roughness).", ge=0)
    size: float = field(5000.0, unit="m", description="Edge of the square site (the thesis's CR DTM: 5 x 5 km^2, 7.1).", gt=0)
    pixel_size: float = field(2.0, unit="m", description="DTM resolution r_DTM (the CR DTM: 2 m/px, 7.1).", gt=0)
    center_lat: float = field(-89.444, unit="deg", description="Latitude of the site centre (CR of Table 8-3).", ge=-90, le=-60)
    center_lon: float = field(-137.2911, unit="deg", description="East longitude of the site centre (CR of Table 8-3).", ge=-360, le=360)
    regional_tilt: float = field(2.0, unit="deg", description="Slope of the regional trend plane.", ge=0, lt=45)
    regional_tilt_azimuth: float = field(60.0, unit="deg", description="Downhill direction of the trend plane, clockwise from grid north.")
    ridge_height: float = field(250.0, unit="m", description="Height of the north-south ridge crest above its foot.", ge=0)
    ridge_width: float = field(2000.0, unit="m", description="Full width at half height of the ridge (Gaussian cross-section).", gt=0)
    crater_min_diameter: float = field(6.0, unit="m", description="Smallest crater generated (about 3 px).", gt=0)
    crater_max_diameter: float = field(400.0, unit="m", description="Largest crater generated.", gt=0)
    crater_density: float = field(0.0794, unit="m-2", description="Coefficient a of the cumulative crater SFD N(>=D) = a (D / 1 m)^-b per m^2; 0.0794 = 10^-1.1, the lunar equilibrium of Trask 1966 (10^10.9 D^-2 per 10^6 km^2).", gt=0)
    crater_exponent: float = field(2.0, unit="1", description="Exponent b of the cumulative crater SFD (equilibrium: 2).", gt=0)
    crater_saturation: float = field(0.5, unit="1", description="Fraction of the equilibrium density actually placed (saturation below equilibrium).", gt=0, le=1)
    fresh_fraction: float = field(0.1, unit="1", description="Fraction of fresh (Fig. 7-9 Pike) craters; the rest are degraded.", ge=0, le=1)
    degraded_min_depth_fraction: float = field(0.15, unit="1", description="Shallowest degraded crater: depth as fraction of the fresh Pike depth.", gt=0, le=1)
    rock_abundance: float = field(0.03, unit="1", description="Cumulative fractional area k covered by rocks of all sizes (Golombek & Rapp 1997 model).", gt=0, lt=0.5)
    boulder_min_diameter: float = field(1.0, unit="m", description="Smallest boulder generated.", gt=0)
    boulder_max_diameter: float = field(8.0, unit="m", description="Largest boulder generated.", gt=0)
    roughness_rms_slope: float = field(3.0, unit="deg", description="RMS slope of the fractal roughness over `roughness_baseline` (lunar highlands at 17 m: ~5-10 deg, Rosenburg et al. 2011).", ge=0, lt=60)
    roughness_baseline: float = field(17.0, unit="m", description="Baseline of `roughness_rms_slope` (the LOLA 5-spot baseline).", gt=0)
    roughness_hurst: float = field(0.8, unit="1", description="Hurst exponent H of the fractal roughness (lunar: 0.7-0.95, Rosenburg et al. 2011).", gt=0, lt=1)
    roughness_corner_wavelength: float = field(200.0, unit="m", description="Wavelength above which the fractal spectrum is flat (rolls off).", gt=0)
    nodata_holes: bool = field(True, unit="1", description="Blank large permanently shadowed areas as nodata, like the CR DTM's voids (7.1).")
    shadow_sun_elevation: float = field(1.5, unit="deg", description="Highest sun elevation at the site: pixels shadowed at all azimuths at this elevation are permanently shadowed.", gt=0, lt=90)
    shadow_azimuths: int = field(8, unit="1", description="Number of sun azimuths (evenly spaced) tested for permanent shadow.", ge=1)
    min_hole_area: float = field(2000.0, unit="m2", description="Permanently shadowed areas at least this large become nodata; smaller ones are kept as 'interpolated' in the quality raster.", ge=0)

    @model_validator(mode="after")
    def _ranges(self) -> "SyntheticSiteConfig":
        if self.crater_max_diameter <= self.crater_min_diameter:
            raise ValueError("crater_max_diameter must exceed crater_min_diameter")
        if self.boulder_max_diameter <= self.boulder_min_diameter:
            raise ValueError("boulder_max_diameter must exceed boulder_min_diameter")
        if self.size < 16 * self.pixel_size:
            raise ValueError(f"size {self.size} m holds fewer than 16 pixels of {self.pixel_size} m")
        return self


class LandingZoneConfig(StrictModel):
    """The landing zone inside the site (8.1: 1 x 1 km^2, +-500 m around the nominal site)."""

    center: tuple[float, float] | None = field(None, unit="m", description="Centre (x, y) in the DTM's CRS; null = centre of the DTM.")
    size: float = field(1000.0, unit="m", description="Edge of the square landing zone.", gt=0)


class SiteConfig(StrictModel):
    """One landing site: a user DTM (``dtm``) or the embedded synthetic site (``synthetic``)."""

    dtm: str | None = field(None, unit="1", description="Path of a GDAL-readable DTM (GeoTIFF, PDS3 .LBL/.IMG, ISIS .cub), heights in m, square pixels, with a CRS.")
    quality: str | None = field(None, unit="1", description="Optional quality raster on the DTM grid (Fig. 8-4 codes: 0 no data, 1 interpolated, 2 image matched).")
    illumination: str | None = field(None, unit="1", description="Optional 8-bit illumination image on the DTM grid (8.1 used an ortho-image); null = computed from the DTM.")
    synthetic: SyntheticSiteConfig | None = field(None, unit="1", description="Parameters of the synthetic site; used when `dtm` is null.")
    landing_zone: LandingZoneConfig = field(LandingZoneConfig, unit="1", description="The landing zone (8.1).")
    sun_azimuth: float = field(143.3, unit="deg", description="Sun azimuth, clockwise from grid north (8.1: 143.3 deg at CR).")
    sun_elevation: float = field(1.12, unit="deg", description="Sun elevation above the horizontal (8.1: 1.12 deg at CR).", gt=-90, lt=90)

    @model_validator(mode="after")
    def _one_source(self) -> "SiteConfig":
        if (self.dtm is None) == (self.synthetic is None):
            raise ValueError("a site needs exactly one of `dtm` (a DTM file) or `synthetic` (the embedded site)")
        if self.dtm is None and (self.quality or self.illumination):
            raise ValueError("`quality` / `illumination` files belong to a `dtm` site; the synthetic site makes its own")
        return self


class TerrainConfig(StrictModel):
    """Settings of the robust moving-window plane fit (thesis 7.2)."""

    lander: str = field("RLL", unit="1", description="Lander (key of `landers`) whose footprint d_FP sets the window (7.2).")
    footprint: float | None = field(None, unit="m", description="Footprint d_FP overriding the lander's pad-circle diameter; null = from the lander spec.", gt=0)
    outlier_rejection: bool = field(True, unit="1", description="Deterministic-consensus outlier detection before the least-squares plane (7.2); false = plain least squares.")
    outlier_threshold: float = field(1.0, unit="1", description="Outlier if |e_i| > k sigma_w; k = 1 is the thesis's rule (7.2). See docs/terrain.md on its bias.", gt=0)
    block_rows: int = field(512, unit="1", description="Rows per block of the out-of-memory path (each block is read with a halo of (n-1)/2 rows).", ge=1)
    threads: int = field(1, unit="1", description="Blocks processed concurrently (the numba kernel releases the GIL); results do not depend on it.", ge=1)
    quantile: float = field(0.9, unit="1", description="Quantile reported in statistics.csv (Fig. 7-15 uses 90 %).", gt=0, lt=1)
