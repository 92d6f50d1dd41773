"""landsafe.terrain: landing-site characterisation (thesis ch. 7, 8.1, 9.3).

Sub-modules, each with one job (import them directly; this package imports nothing heavy so
that ``landsafe.terrain.features`` stays fast to import in the touchdown simulator):

* ``features``      -- Pike crater and half-sphere boulder height fields (7.3, Fig. 7-9)
* ``dem``           -- user DTMs (GeoTIFF, PDS3, ISIS) with their DN -> height rule (``read_dem``; every
                       other raster goes through ``landsafe.raster``)
* ``robust_plane``  -- deterministic-consensus robust plane fit, eq. 7.1-7.6, 7.12
* ``plane_sigma``   -- sigma_S, sigma_R consistent with the 1 sigma_w outlier rule (``sigma_calibration``: its tables)
* ``characterize``  -- slope, roughness and their sigmas on a moving window, eq. 7.7-7.13
* ``synthetic``     -- the embedded synthetic lunar south-polar landing site
* ``illumination``  -- shadow / incidence map and hillshade (9.3)
* ``statistics``    -- statistics table, maps and distributions (Figs. 7-13..7-15)
* ``stage``         -- the stage's steps, one ``run_<rule>`` per rule (``targets``: the rule file's helpers)
* ``config``        -- ``SiteConfig``, ``SyntheticSiteConfig``, ``LandingZoneConfig``, ``TerrainConfig``
"""
