"""Numbers of docs/validation.md, each read from a run directory's files (dem.nc, sh.nc,
compare.nc, run_times.toml; names in README "Output files" and docs/compare.md).

Every function takes a rundata.Run (or a directory) and returns plain floats; NaN where
the file or variable is missing, so a partial campaign still gives a document."""
import functools
import math
import os

import numpy as np

from ..rundata import Missing, Run, nearest

NAN = float("nan")
_runs = {}


def run(d):
    """One Run per directory (the files stay open while the document is written)."""
    d = os.path.abspath(d)
    if d not in _runs:
        _runs[d] = Run(d)
    return _runs[d]


def safe(f, *a, default=NAN):
    """f(*a), or default where a run is absent (None) or lacks what f reads."""
    if any(x is None for x in a):
        return default
    try:
        return f(*a)
    except (Missing, KeyError, IndexError, ValueError, ZeroDivisionError):
        return default


def released_mass(r):
    if r.has("dem", "mass"):
        return float(np.nansum(r.var("dem", "mass")))
    return float(r.var("sh", "mass")[0])


def retained_percent(d, model="dem"):
    """The mass held back by the dam at the last record, % of the released mass."""
    r = run(d)
    return safe(lambda: 100.0 * float(r.var(model, "mass_retained")[-1]) / model_mass(r, model))


def model_mass(r, model):
    return released_mass(r) if model == "dem" else float(r.var("sh", "mass")[0])


def retained_series(r, model):
    return r.time(model), 100.0 * r.var(model, "mass_retained") / model_mass(r, model)


def retained_peak(r, model="dem"):
    """(largest retained mass over the run in % of the released mass, its time)."""
    tt, m = retained_series(r, model)
    i = int(np.nanargmax(m))
    return float(m[i]), float(tt[i])


def retained_at(r, model, t):
    tt, m = retained_series(r, model)
    return float(m[nearest(tt, t)])


def dem_rest_mass_from(r, s0):
    """DEM mass slower than output.rest_speed at the last record with s0 <= s <= dam face and
    |y| <= dam width / 2 + 2 dam height (the retained region's width), % of the released mass.
    With s0 = the cap's upper edge it shows whether the dead zone reaches into the cap's
    footprint, which the retained region leaves out."""
    p, _, w, h = dam(r)
    s, y = r.var("dem", "s", -1), r.var("dem", "y", -1)
    v2 = sum(r.var("dem", c, -1) ** 2 for c in ("u", "v", "w"))
    rest = r.get("output", "rest_speed", 0.02)
    on = (s >= s0) & (s <= p) & (np.abs(y) <= 0.5 * w + 2 * h) & (v2 < rest * rest)
    if r.has("dem", "active"):
        on &= r.var("dem", "active", -1) > 0
    return 100.0 * float(np.sum(r.var("dem", "mass")[on])) / released_mass(r)


def end_time(r, model="dem"):
    return float(r.time(model)[-1])


def dem_rest(r):
    """(kinetic energy at the end / its peak, the last time the kinetic energy exceeded 1 % of
    its peak, the front's advance over the last 10 % of the run in m)."""
    t, ke = r.time("dem"), r.var("dem", "kinetic_energy")
    peak = float(np.nanmax(ke))
    above = np.nonzero(ke > 0.01 * peak)[0]
    t_stop = float(t[above[-1]]) if len(above) else 0.0
    f = r.var("dem", "front_s")
    k = nearest(t, 0.9 * t[-1])
    return float(ke[-1] / peak) if peak > 0 else NAN, t_stop, float(f[-1] - f[k])


def dam(r):
    return (r.get("dam", "position", NAN), r.get("dam", "thickness", 0.01), r.get("dam", "width", 0.16),
            r.get("dam", "height", NAN))


@functools.cache  # one pass over every particle path per run, read by three sections and a figure
def overflow_dem(r):
    """Mass over the dam's top: particles whose path crosses the dam's mid-plane s = position +
    thickness / 2 with |y| <= width / 2 (there is no other way past that plane), % of the
    released mass, and its time series (cumulative, at the records)."""
    p, th, w, _ = dam(r)
    sc = p + 0.5 * th
    t = r.time("dem")
    s, y, m = r.var("dem", "s"), r.var("dem", "y"), r.var("dem", "mass")
    s = np.where(np.isfinite(s), s, -np.inf)
    past = s > sc
    first = np.where(past.any(axis=0), past.argmax(axis=0), -1)
    idx = np.nonzero(first > 0)[0]
    k = first[idx]
    s0, s1 = s[k - 1, idx], s[k, idx]
    frac = np.clip((sc - s0) / np.where(s1 > s0, s1 - s0, 1.0), 0, 1)
    yc = y[k - 1, idx] + frac * (y[k, idx] - y[k - 1, idx])
    over = np.abs(yc) <= 0.5 * w
    m0 = float(np.nansum(m))
    series = np.array([np.sum(m[idx][over & (k <= j)]) for j in range(len(t))]) * 100.0 / m0
    return float(series[-1]) if len(series) else NAN, t, series


def settled_by(t, series, share=0.99):
    """The first time a cumulative series reaches `share` of its final value (0 if it stays 0)."""
    t, series = np.asarray(t, dtype=float), np.asarray(series, dtype=float)
    final = float(series[-1]) if len(series) else NAN
    if not final > 0:
        return 0.0 if final == 0 else NAN
    return float(t[np.nonzero(series >= share * final)[0][0]])


def overflow_sh(r):
    """The SH model's own count of the mass over the dam (sh.nc mass_over_dam: what crossed the
    crest within the dam's width, docs/physics.md §6), % of the released mass: (final, t, series)."""
    t = r.time("sh")
    pct = 100.0 * np.asarray(r.var("sh", "mass_over_dam"), dtype=float) / float(r.var("sh", "mass")[0])
    return float(pct[-1]), t, pct


def box_cells(r, s0, s1, ymax):
    s, y = r.var("compare", "s"), r.var("compare", "y")
    return (np.abs(y)[:, None] <= ymax) & (s[None, :] >= s0) & (s[None, :] <= s1)


def subcritical_fraction(r, var, t, length=0.1):
    """Fraction of the wetted cells within `length` upstream of the dam face (|y| <= width/2)
    with Fr < 1 at the record nearest t (paper Fig. 11a: subcritical in front of the dam)."""
    p, _, w, _ = dam(r)
    i = nearest(r.time("compare"), t)
    fr = r.var("compare", var, i)
    box = box_cells(r, p - length, p, 0.5 * w) & np.isfinite(fr)
    if var == "froude_sh":
        box &= r.var("compare", "h_sh", i) >= r.get("compare", "wet_depth", 1e-3)
    n = int(box.sum())
    return float(np.sum(fr[box] < 1.0) / n) if n else NAN


def mean_finite(x):
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return float(x.mean()) if len(x) else NAN


def breakdown_near_far(r):
    """Time means (over the records where defined) of the breakdown fraction near the dam
    and far from it (compare.nc)."""
    return mean_finite(r.var("compare", "breakdown_fraction_near_dam")), \
        mean_finite(r.var("compare", "breakdown_fraction_far"))


def centreline(r, var, t):
    """compare.nc `var` along y = 0 at the record nearest t."""
    i = nearest(r.time("compare"), t)
    y = r.var("compare", "y")
    return r.var("compare", "s"), r.var("compare", var, i)[nearest(y, 0.0)]


def profile(r, station, t):
    """(n, u, density) of the DEM velocity profile over depth at a station, nearest record."""
    i = nearest(r.time("compare"), t)
    return (r.var("compare", "profile_n")[i, station], r.var("compare", "profile_u")[i, station],
            r.var("compare", "profile_density")[i, station])


def station_index(r, offset):
    """Index of the compare.nc station nearest dam face + offset (m)."""
    return nearest(r.var("compare", "station_s"), dam(r)[0] + offset)


def profile_alpha(r, station, t):
    """Shape factor of the station's profile, sum(rho u^2) / (sum rho * u_bar^2) over its
    layers (1 = uniform plug, as Savage-Hutter assumes); NaN if the column is empty or slow."""
    n, u, rho = profile(r, station, t)
    ok = np.isfinite(u) & np.isfinite(rho) & (rho > 0)
    if ok.sum() < 2:
        return NAN
    m = rho[ok]
    ub = float(np.sum(m * u[ok]) / np.sum(m))
    if abs(ub) < r.get("compare", "min_speed", 0.05):
        return NAN
    return float(np.sum(m * u[ok] ** 2) / (np.sum(m) * ub * ub))


def profile_speeds(r, station, t):
    """(layers with material, mass-weighted mean speed, fastest layer's speed) of a station's
    velocity profile: tells a dead zone under a moving top layer (mean slow, top fast) from an
    empty or resting column, where the shape factor is undefined."""
    n, u, rho = profile(r, station, t)
    ok = np.isfinite(u) & np.isfinite(rho) & (rho > 0)
    if not ok.any():
        return 0, NAN, NAN
    m = rho[ok]
    return int(ok.sum()), float(np.sum(m * u[ok]) / np.sum(m)), float(np.max(np.abs(u[ok])))


def near_dam_l1(r, near=True):
    """Time mean of sum |dh| / sum max(h_dem, h_sh) over the wetted cells within
    compare.near_dam_distance of the dam footprint (near) or the other wetted cells (far)."""
    p, th, w, _ = dam(r)
    dist = r.get("compare", "near_dam_distance", 0.1)
    s, y = r.var("compare", "s"), r.var("compare", "y")
    ds = np.maximum(np.maximum(p - s, s - (p + th)), 0.0)[None, :]
    dy = np.maximum(np.abs(y) - 0.5 * w, 0.0)[:, None]
    mask = np.hypot(ds, dy) <= dist
    if not near:
        mask = ~mask
    wet = r.get("compare", "wet_depth", 1e-3)
    vals = []
    for i in range(len(r.time("compare"))):
        hd, hs = r.var("compare", "h_dem", i), r.var("compare", "h_sh", i)
        hd, hs = np.nan_to_num(hd), np.nan_to_num(hs)
        cells = mask & ((hd >= wet) | (hs >= wet))
        den = np.sum(np.maximum(hd, hs)[cells])
        if den > 0:
            vals.append(np.sum(np.abs(hd - hs)[cells]) / den)
    return mean_finite(vals)


def runout_p99(r):
    """The DEM run-out, m: compare.nc's runout_dem_p99 (compare/fields.cpp, dem_runout: the 99th
    percentile of s of the particles on the chute slower than output.rest_speed at the last
    record); NaN where no particle is at rest."""
    return attr(r, "runout_dem_p99")


def isolated_fraction(r):
    """Fraction of the active particles with at most one contact at the last record: grains
    alone on the bed or in flight, the 'dispersive border' of the paper's Figs. 6, 7."""
    c = r.var("dem", "contacts", -1)
    if r.has("dem", "active"):
        c = c[r.var("dem", "active", -1) > 0]
    return float(np.mean(c <= 1)) if len(c) else NAN


def attr(r, name, f="compare"):
    ds = r.ds(f)
    return float(ds.getncattr(name)) if name in ds.ncattrs() else NAN


def file_wall_seconds(d, part):
    """The wall time a run wrote into its own file (the global attribute `wall_time` of sh.nc:
    a `chuteflow sh` run, which writes no run_times.toml), NaN without one."""
    return safe(attr, run(d), "wall_time", part)


def wall_seconds(d):
    """Wall time of each part (run_times.toml); a part reused from a seeded directory
    (seeded_from.txt, written by scripts/validate-paper) or taken from a sibling run (its
    `taken_from`, chuteflow paired --sh-from or --dem-from) takes that directory's time, or the
    time its file holds where that directory has no run_times.toml (file_wall_seconds)."""
    r = run(d)
    out = {}
    for k, v in r.times_file.items():
        if not isinstance(v, dict):
            continue
        src = os.path.join(d, v["taken_from"]) if v.get("taken_from") else None
        if src and os.path.isdir(src) and os.path.abspath(src) != os.path.abspath(d):
            out[k] = wall_seconds(src).get(k, NAN)
            if not math.isfinite(out[k]):
                out[k] = file_wall_seconds(src, k)
        else:
            out[k] = float(v.get("wall_seconds", NAN))
    seed = os.path.join(d, "seeded_from.txt")
    if os.path.exists(seed):
        with open(seed) as f:
            src = os.path.join(d, f.read().strip())  # relative to d (an absolute path stays)
        if os.path.isdir(src) and os.path.abspath(src) != os.path.abspath(d):
            for k, v in wall_seconds(src).items():
                out.setdefault(k, v)
    return out


def particles(r):
    return int(r.ds("dem").dimensions["particle"].size)


def dem_steps(r):
    ds = r.ds("dem")
    dt = float(ds.getncattr("time_step")) if "time_step" in ds.ncattrs() else NAN
    return end_time(r) / dt if dt > 0 else NAN


def fmt_pct(x, nd=1):
    return "n/a" if x is None or not math.isfinite(x) else f"{x:.{nd}f} %"


def fmt_num(x, nd=3, unit=""):
    if x is None or not math.isfinite(x):
        return "n/a"
    return f"{x:.{nd}g}{unit}"
