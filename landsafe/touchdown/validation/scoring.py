"""Quantitative validation measures (thesis 5.1.1): correlation (eq. 5.1), weighted error (eq. 5.2).

``score_against_csv(ds, path)`` scores a simulated time series (the Dataset of
``simulate_touchdown(..., record=True)``) against measured channels in a CSV file with a ``time``
column [s] and any of the channel columns of :data:`CHANNELS` in the thesis's units (deg, deg/s,
kN, mm, as in Tables 5-2..5-5). The simulation is interpolated linearly at the measured times
(both series start at first contact, t = 0 of the test, 5.2.2).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

# channel -> (dataset variable, selector, scale to thesis unit, thesis unit)
CHANNELS: dict[str, tuple[str, dict, float, str]] = {
    "r": ("rate_r", {}, math.degrees(1.0), "deg s-1"),
    "q": ("rate_q", {}, math.degrees(1.0), "deg s-1"),
    "p": ("rate_p", {}, math.degrees(1.0), "deg s-1"),
    "Psi": ("yaw", {}, math.degrees(1.0), "deg"),
    "Theta": ("pitch", {}, math.degrees(1.0), "deg"),
    "Phi": ("roll", {}, math.degrees(1.0), "deg"),
    **{f"F_p{i}": ("primary_force", {"leg": i}, -1e-3, "kN") for i in range(1, 5)},
    **{f"s_p{i}": ("primary_stroke", {"leg": i}, -1e3, "mm") for i in range(1, 5)},
    **{f"F_s{i}{j}": ("secondary_force", {"leg": i, "strut": j}, -1e-3, "kN") for i in range(1, 5) for j in (1, 2)},
    **{f"s_s{i}{j}": ("secondary_extension", {"leg": i, "strut": j}, -1e3, "mm") for i in range(1, 5) for j in (1, 2)},
}
"""Measured-channel names (thesis notation) -> how to read them from the simulated Dataset.
Sign conventions follow the thesis text: primary-strut force and stroke negative in compression
(5.2.2: F_p1 ~ -6.3 kN, s_p1 ~ -95 mm); secondary-strut force and stroke positive in compression,
negative in tension (5.2.4: F_s11 ~ 2.9 kN; 5.2.5: F_s11 ~ -2.6 kN; eq. 6.15/6.16)."""


def correlation(s, m) -> float:
    """Empirical correlation coefficient rho of simulated s_i and measured m_i (eq. 5.1)."""
    s = np.asarray(s, dtype=float)
    m = np.asarray(m, dtype=float)
    if s.shape != m.shape or s.size < 2:
        raise ValueError(f"correlation needs two equally long series of >= 2 samples, got {s.shape} and {m.shape}")
    ds, dm = s - s.mean(), m - m.mean()
    den = math.sqrt(float(np.sum(ds * ds) * np.sum(dm * dm)))
    return float(np.sum(ds * dm) / den) if den > 0.0 else math.nan


def weighted_absolute_error(s, m) -> float:
    """e_wa = sum |s_i - m_i| |m_i| / sum |m_i| (eq. 5.2), in the unit of the series."""
    s = np.asarray(s, dtype=float)
    m = np.asarray(m, dtype=float)
    if s.shape != m.shape or s.size < 1:
        raise ValueError(f"weighted_absolute_error needs two equally long series, got {s.shape} and {m.shape}")
    w = np.abs(m)
    return float(np.sum(np.abs(s - m) * w) / np.sum(w)) if np.sum(w) > 0.0 else math.nan


def simulated_channel(ds, channel: str, times) -> np.ndarray:
    """Simulated values of ``channel`` (thesis unit) at ``times`` [s]."""
    if channel not in CHANNELS:
        raise ValueError(f"unknown measured channel {channel!r}; known: {sorted(CHANNELS)}")
    var, sel, scale, _ = CHANNELS[channel]
    series = ds[var].sel(**sel) if sel else ds[var]
    return np.interp(np.asarray(times, dtype=float), ds["time"].values, series.values * scale)


def score_against_csv(ds, path: str | Path) -> list[dict]:
    """Rows (channel, rho, e_wa, unit, n) of eq. 5.1/5.2 for every known channel in the CSV ``path``."""
    path = Path(path)
    with path.open(newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows or "time" not in rows[0]:
        raise ValueError(f"{path}: needs a header with a 'time' column [s] and measured channels")
    times = np.array([float(r["time"]) for r in rows])
    out = []
    for channel in rows[0]:
        if channel == "time":
            continue
        if channel not in CHANNELS:
            raise ValueError(f"{path}: unknown channel column {channel!r}; known: {sorted(CHANNELS)}")
        m = np.array([float(r[channel]) for r in rows])
        s = simulated_channel(ds, channel, times)
        out.append({"channel": channel, "rho": correlation(s, m), "e_wa": weighted_absolute_error(s, m),
                    "unit": CHANNELS[channel][3], "n": int(m.size)})
    return out
