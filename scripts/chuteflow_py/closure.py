"""The closure learnt from the grains (docs/closure.md): the figures of `chuteflow closure DIR` from
DIR/closure.nc, and the report section "Rheology or depth-averaging?" from DIR/compare.nc (SH with
the case's friction) and DIR/closure/compare.nc (SH with the fitted Pouliquen-Forterre law), both
against the same DEM.

    /usr/bin/python3 scripts/report.py closure DIR   # DIR/figures/closure_*.png
"""
import math
import os

import numpy as np
from netCDF4 import Dataset

from .page import table
from .plotting import plt, save
from .rundata import Missing, Run, finite, fmt, scalar_attrs

SUB = "closure"  # DIR/closure/: sh.nc and compare.nc of the SH run with the fitted law


class _Dir:
    """What plotting.save needs of a run: the directory."""

    def __init__(self, d):
        self.dir = d


def read_fit(d):
    """{name: array or float} of DIR/closure.nc."""
    path = os.path.join(d, "closure.nc")
    if not os.path.exists(path):
        raise Missing(f"{path} (run `chuteflow closure DIR` or `chuteflow paired --closure`)")
    with Dataset(path) as ds:
        out = {}
        for k, v in ds.variables.items():
            x = np.ma.filled(np.ma.asarray(v[:], dtype=float), np.nan)
            out[k] = float(x) if x.ndim == 0 else x
    return out


def law(f, h, fr, moving=True):
    """The fitted mu_d(h, Fr) or mu_s(h) (docs/physics.md §6)."""
    t1, t2 = math.tan(math.radians(f["pouliquen_delta1_deg"])), math.tan(math.radians(f["pouliquen_delta2_deg"]))
    b, L, g = f["pouliquen_beta"], f["pouliquen_L"], f["pouliquen_gamma"]
    if not moving:
        return t1 + (t2 - t1) / (1 + h / L)
    return t1 + (t2 - t1) / (b * h / (L * (fr + g)) + 1)


def figures(d):
    """closure_mu_h.png (mu_eff against h / h_stop) and closure_mu_fr.png (against Fr); the HTML <img>s."""
    f = read_fit(d)
    h, fr, mu, w, mov = (f[k] for k in ("sample_h", "sample_froude", "sample_mu_eff", "sample_weight",
                                        "sample_moving"))
    moving = mov > 0.5
    hs = f["h_stop_incline"]
    scale, xlabel = (hs, "h / h_stop (h_stop of the fitted law at the chute's inclination)") if finite(hs) and hs > 0 \
        else (f["pouliquen_L"], "h / L (the fitted law has no h_stop at the chute's inclination)")
    bands = np.nanquantile(fr[moving], [0, 1 / 3, 2 / 3, 1]) if moving.any() else np.array([0, 1])
    colors = ["tab:blue", "tab:green", "tab:orange"]
    imgs = []
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    hh = np.geomspace(max(np.nanmin(h), 1e-4), np.nanmax(h), 100)
    for k in range(len(bands) - 1):
        sel = moving & (fr >= bands[k]) & (fr <= bands[k + 1])
        ax.scatter(h[sel] / scale, mu[sel], s=3, alpha=0.25, color=colors[k % 3], rasterized=True)
        mid = 0.5 * (bands[k] + bands[k + 1])
        ax.plot(hh / scale, law(f, hh, mid), color=colors[k % 3], lw=2,
                label=f"moving, Fr {bands[k]:.2f}–{bands[k + 1]:.2f}: law at Fr = {mid:.2f}")
    rest = ~moving
    ax.scatter(h[rest] / scale, mu[rest], s=3, alpha=0.25, color="0.4", rasterized=True)
    ax.plot(hh / scale, law(f, hh, 0, moving=False), color="k", lw=2, ls="--", label="at rest: mu_s(h)")
    ax.axhline(f["mu_constant"], color="tab:red", lw=1, ls=":", label=f"best constant mu = {f['mu_constant']:.3f}")
    ax.set_xscale("log")
    ax.set_ylim(0, min(2.0, np.nanquantile(mu, 0.995) * 1.2))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("DEM basal mu_eff")
    ax.set_title("DEM basal friction and the fitted Pouliquen–Forterre law")
    ax.legend(fontsize=7, loc="lower right", framealpha=0.9)  # "best" would search every sample
    imgs.append(save(fig, _Dir(d), "closure_mu_h"))

    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    hb = np.nanquantile(h[moving], [0, 1 / 3, 2 / 3, 1]) if moving.any() else np.array([0, 1])
    ff = np.linspace(0, np.nanquantile(fr[moving], 0.99) if moving.any() else 1, 100)
    for k in range(len(hb) - 1):
        sel = moving & (h >= hb[k]) & (h <= hb[k + 1])
        ax.scatter(fr[sel], mu[sel], s=3, alpha=0.25, color=colors[k % 3], rasterized=True)
        mid = 0.5 * (hb[k] + hb[k + 1])
        ax.plot(ff, law(f, mid, ff), color=colors[k % 3], lw=2,
                label=f"h {1e3 * hb[k]:.0f}–{1e3 * hb[k + 1]:.0f} mm: law at h = {1e3 * mid:.0f} mm")
    ax.axhline(f["mu_constant"], color="tab:red", lw=1, ls=":", label="best constant mu")
    ax.set_xlabel("Fr = |U| / sqrt(g cos zeta h)")
    ax.set_ylabel("DEM basal mu_eff")
    ax.set_ylim(0, min(2.0, np.nanquantile(mu[moving], 0.995) * 1.2) if moving.any() else 1)
    ax.set_title(f"moving cells: RMS residual {f['rms_law']:.3f} (law), {f['rms_constant']:.3f} (constant)")
    ax.legend(fontsize=7, loc="lower right", framealpha=0.9)  # "best" would search every sample
    imgs.append(save(fig, _Dir(d), "closure_mu_fr"))
    return imgs


def fit_table(f):
    rows = [("delta1", "deg", f"{f['pouliquen_delta1_deg']:.2f}"),
            ("delta2", "deg", f"{f['pouliquen_delta2_deg']:.2f}"),
            ("beta", "1", f"{f['pouliquen_beta']:.4g}"),
            ("L", "m", f"{f['pouliquen_L']:.4g}"),
            ("Gamma", "1", f"{f['pouliquen_gamma']:.4g}"),
            ("RMS residual of the law (moving, mass-weighted)", "1", f"{f['rms_law']:.4f}"),
            (f"RMS residual of the best constant mu = {f['mu_constant']:.3f}", "1", f"{f['rms_constant']:.4f}"),
            ("K measured in extension (median) / SH K_act", "1", f"{fmt(f['k_extension'])} / {f['k_active']:.3f}"),
            ("K measured in compression (median) / SH K_pass", "1",
             f"{fmt(f['k_compression'])} / {f['k_passive']:.3f}"),
            ("shape factor alpha (mean over moving cells) / SH", "1", f"{fmt(f['alpha_mean'])} / 1"),
            ("non-hydrostatic ratio Pi (mean over moving cells) / SH", "1", f"{fmt(f['pressure_ratio_mean'])} / 1")]
    return table(rows, ["closure.nc", "unit", "value"])


def _mean(run, v):
    x = run.var("compare", v)
    return float(np.nanmean(x)) if np.isfinite(x).any() else float("nan")


def _final(run, name, v):
    x = run.var(name, v)
    return float(x[-1]) if len(x) else float("nan")


def _peak_force(run, name):
    if not run.has(name, "dam_force_s"):
        return float("nan"), float("nan")
    f = run.var(name, "dam_force_s")
    return (float(np.nanmax(f)), float(f[-1])) if len(f) else (float("nan"), float("nan"))


def comparison(run, second):
    """{metric: (unit, DEM, SH case friction, SH closure)} (docs/closure.md)."""
    out = {}
    for label, v in (("L1(h), mean over the records", "l1_h"), ("L1(u), mean over the records", "l1_u"),
                     ("breakdown fraction near the dam, mean", "breakdown_fraction_near_dam"),
                     ("breakdown fraction far from the dam, mean", "breakdown_fraction_far")):
        out[label] = ("1", float("nan"), _mean(run, v), _mean(second, v))
    for label, v in (("L1(h) at the final record", "l1_h"), ("L1(u) at the final record", "l1_u")):
        out[label] = ("1", float("nan"), _final(run, "compare", v), _final(second, "compare", v))
    a, b = scalar_attrs(run.ds("compare")), scalar_attrs(second.ds("compare"))
    out["run-out: largest s of a wetted cell, final"] = ("m", a.get("runout_dem", math.nan),
                                                         a.get("runout_sh", math.nan), b.get("runout_sh", math.nan))
    out["retained mass, final"] = ("kg", _final(run, "compare", "mass_retained_dem"),
                                   _final(run, "compare", "mass_retained_sh"),
                                   _final(second, "compare", "mass_retained_sh"))
    pd, pc, ps = _peak_force(run, "dem"), _peak_force(run, "sh"), _peak_force(second, "sh")
    out["force on the dam along s, peak"] = ("N", pd[0], pc[0], ps[0])
    out["force on the dam along s, final"] = ("N", pd[1], pc[1], ps[1])
    return out


def _closer(c, key):
    """'closer to' / 'farther from' the DEM: the fitted closure's value against the case friction's."""
    dem, a, b = c[key][1:]
    if not all(finite(x) for x in (dem, a, b)):
        return None
    da, db = abs(a - dem), abs(b - dem)
    if abs(da - db) <= 1e-6 * max(abs(dem), abs(a), abs(b), 1e-12):
        return "as close to"
    return "closer to" if db < da else "farther from"


def verdict(c):
    """The sentence on what the closure removes and what it does not, with the numbers."""
    l1c, l1s = c["L1(h), mean over the records"][2:]
    nc, ns = c["breakdown fraction near the dam, mean"][2:]
    u_c, u_s = c["L1(u), mean over the records"][2:]
    if not all(finite(x) for x in (l1c, l1s, nc, ns)):
        return "<p class=missing>The verdict needs L1(h) and the breakdown fraction of both SH runs.</p>"
    removed = 100 * (l1c - l1s) / l1c if l1c > 0 else float("nan")
    parts = []
    for key, what, unit in (("retained mass, final", "the retained mass", "kg"),
                            ("force on the dam along s, peak", "the peak force on the dam", "N"),
                            ("run-out: largest s of a wetted cell, final", "the run-out", "m")):
        way = _closer(c, key)
        if way:
            dem, a, b = c[key][1:]
            than = "as with" if way == "as close to" else "than with"
            parts.append(f"{what} {fmt(b)} {unit} is {way} the DEM's {fmt(dem)} {unit} {than} the case "
                         f"friction ({fmt(a)} {unit})")
    others = ("; " + "; ".join(parts)) if parts else ""
    return (f"<p><b>What the closure does not remove.</b> With the friction law fitted to the DEM's own basal "
            f"friction, the mean L1(h) goes from {fmt(l1c)} to {fmt(l1s)} ({fmt(removed)} % of it removed) and L1(u) "
            f"from {fmt(u_c)} to {fmt(u_s)}; the mean breakdown fraction near the dam is {ns:.2f} (case friction "
            f"{nc:.2f}){others}. The L1(h) of {fmt(l1s)} that remains with the grains' own rheology is the "
            f"depth-averaging error: a velocity profile that is not a plug (alpha), a non-hydrostatic basal "
            f"pressure (Pi), an earth-pressure ratio K that the Savage–Hutter K_act/K_pass do not give and the "
            f"dead zone under the moving layer, none of which a basal friction law can change.</p>")


def sec_closure(run):
    """Report section "Rheology or depth-averaging?"."""
    second = Run(os.path.join(run.dir, SUB))
    if "compare" not in second.files:
        raise Missing(f"{SUB}/compare.nc, the SH run with the fitted closure (`chuteflow paired --closure`)")
    f = read_fit(run.dir)
    c = comparison(run, second)
    rows = [(k, unit, fmt(dem, "—"), fmt(sc), fmt(ss)) for k, (unit, dem, sc, ss) in c.items()]
    friction = run.get("sh", "friction", "coulomb")
    delta = run.get("material", "basal_friction_deg", float("nan"))
    head = (f"<p>One DEM, two Savage–Hutter runs: the case's own basal friction ({friction}, delta = "
            f"{fmt(delta)}°) and the Pouliquen–Forterre law fitted to the DEM's basal mu_eff against h and Fr "
            f"(<code>closure.toml</code>, docs/closure.md). What the fitted law changes is the rheology; what it "
            f"leaves is the depth-averaging.</p>")
    return (head + table(rows, ["metric", "unit", "DEM", "SH, case friction", "SH, fitted closure"]) + verdict(c) +
            fit_table(f) + "".join(figures(run.dir)))
