"""The model-discrepancy report of a chuteflow run, from its netCDF files alone.

    /usr/bin/python3 scripts/report.py report DIR    # DIR/report.html + DIR/figures/*.png
    /usr/bin/python3 scripts/report.py summary DIR   # DIR/summary.html of a sweep
    /usr/bin/python3 scripts/report.py closure DIR   # DIR/figures/closure_*.png (chuteflow closure)
    cd scripts && /usr/bin/python3 -m chuteflow_py report DIR     # the same

`chuteflow report DIR` and `chuteflow paired` call this; run it by hand to redo or restyle the
figures. It reads DIR/dem.nc, DIR/sh.nc, DIR/compare.nc (names: README "Output files") and
DIR/run_times.toml. A missing file or variable gives a section that says what is missing.
Uses Debian's python3 with matplotlib and netCDF4 (scripts/install-deps).
"""
import html
import os
import sys
import traceback

import numpy as np
from matplotlib.colors import ListedColormap

from .closure import figures as closure_figures
from .closure import sec_closure
from .impact import sec_impact
from .page import table, write_html
from .plotting import dem_top, froude_cmap, map_axes, plt, pmesh, save
from .rundata import (Missing, Run, dry_depth, finite, fmt, grid, nearest, pair_name, profile_xz, released_mass,
                      scalar_attrs, snapshot_indices)
from .summary import summary

EXPERIMENT_RETAINED = 0.175  # paper: 17.5 % of the released mass held by the 80 mm dam at P1, 40 deg
SECTIONS = ["The case", "Particles and depth", "Froude number", "Discrepancy and breakdown",
            "Centre-line profiles", "Velocity over depth", "Time series", "Deposits", "Impact on the dam",
            "Rheology or depth-averaging?", "Metrics"]


def sec_case(run):
    parts = []
    s = run.var("sh", "s") if run.has("sh", "s") else np.linspace(0, 1.915, 400)
    X, Z = profile_xz(run, s)
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(X, Z, "k-", lw=1.5, label="chute surface")
    dX, dZ = np.gradient(X), np.gradient(Z)
    norm = np.hypot(dX, dZ)
    nx, nz = -dZ / norm, dX / norm

    def lab(sv, nv):
        i = np.interp(sv, s, np.arange(len(s)))
        j = np.clip(np.round(i).astype(int), 0, len(s) - 1)
        return np.interp(sv, s, X) + nv * nx[j], np.interp(sv, s, Z) + nv * nz[j]

    if run.get("release", "kind", "cap") == "cap":
        c, r = run.get("release", "cap_position", 0.3095), run.get("release", "cap_radius", 0.1)
        a = np.linspace(0, np.pi, 60)
        ax.fill(*lab(c + r * np.cos(a), r * np.sin(a)), color="tab:orange", alpha=0.6, label="released cap")
    if "dam" in run.case:
        p, t, hgt = (run.get("dam", k, d) for k, d in (("position", 0.65), ("thickness", 0.01), ("height", 0.08)))
        ax.fill(*lab(np.array([p, p + t, p + t, p]), np.array([0, 0, hgt, hgt])), color="tab:blue",
                label=f"dam {1e3 * hgt:.0f} mm")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.legend(fontsize=8)
    ax.set_title(f"side view to scale: {run.case.get('name', '?')}", fontsize=9)
    parts.append(save(fig, run, "01_geometry"))
    common = [(f"{sec}.{k}", fmt(v) if v != "" else "(empty: not used)") for sec in ("chute", "release", "dam", "material", "output")
              for k, v in run.case.get(sec, {}).items()]
    parts.append("<h3>Shared by both models</h3>" + table(common, ["key", "value"]))
    parts.append("<h3>DEM and Savage-Hutter settings side by side</h3>" + settings_side_by_side(run))
    vrows = [(n + ".nc", run.files[n].getncattr("source") if "source" in run.files[n].ncattrs() else "?",
              run.files[n].getncattr("history") if "history" in run.files[n].ncattrs() else "")
             for n in ("dem", "sh", "compare") if n in run.files]
    parts.append("<h3>Versions</h3>" + table(vrows, ["file", "written by", "history"]))
    trows = [(k, f"none: taken from {v['taken_from']}" if v.get("taken_from")
              else f"{v['wall_seconds']:.1f} s" if finite(v.get("wall_seconds")) else "not recorded",
              v.get("finished", "") or "not recorded")
             for k, v in run.times_file.items() if isinstance(v, dict)]
    parts.append("<h3>Run times (wall clock)</h3>" + (table(trows, ["part", "wall time", "finished"]) if trows
                                                      else "<p class=missing>No run_times.toml (written by chuteflow paired).</p>"))
    return "\n".join(parts)


def settings_side_by_side(run):
    """[dem] from dem.nc's case beside [sh] from sh.nc's (each file stores the keys its solver
    read, with the values used); a shorter column is padded with "(no more keys)"."""
    cols, missing = [], []
    for name in ("dem", "sh"):
        sec = run.cases.get(name, {}).get(name)
        if isinstance(sec, dict) and sec:
            cols.append(sorted(sec.items()))
        else:
            cols.append([])
            missing.append(f"{name}.nc" + ("" if name in run.files else " (not found)"))
    if not any(cols):
        return f"<p class=missing>No [dem] or [sh] settings: {', '.join(missing)} store no case.</p>"
    n = max(len(c) for c in cols)

    def cell(c, i, name):
        if i < len(c):
            return f"{name}.{c[i][0]}", fmt(c[i][1]) if c[i][1] != "" else "(empty: not used)"
        return ("(not found)", "—") if not c else (f"(no more {name.upper()} keys)", "—")

    rows = [cell(cols[0], i, "dem") + cell(cols[1], i, "sh") for i in range(n)]
    note = f"<p class=missing>Missing: the case of {', '.join(missing)}.</p>" if missing else ""
    return table(rows, ["DEM key", "value", "SH key", "value"]) + note


def sec_snapshots(run):
    s, y = grid(run)
    t_sh = run.time("sh")
    idx = snapshot_indices(t_sh)
    has_dem = run.has("dem", "s", "y", "u", "v", "w")
    t_dem = run.time("dem") if has_dem else []
    fig, axes = plt.subplots(len(idx), 2, figsize=(11, 2.5 * len(idx) + 0.5), squeeze=False,
                             sharex=True, sharey=True, layout="constrained")
    for r, i in enumerate(idx):
        t = t_sh[i]
        if has_dem:
            j = nearest(t_dem, t)
            sc = dem_top(axes[r][0], run, j)
            map_axes(axes[r][0], run, s, y, f"DEM particles, t = {t_dem[j]:.2f} s")
        else:
            axes[r][0].text(0.5, 0.5, "dem.nc: no particle positions", ha="center", transform=axes[r][0].transAxes)
        h = run.var("sh", "h", i)
        pm = pmesh(axes[r][1], s, y, np.where(h > dry_depth(run), h * 1e3, np.nan),
                   cmap="magma_r", vmin=0)
        map_axes(axes[r][1], run, s, y, f"SH depth h (mm), t = {t:.2f} s")
        fig.colorbar(pm, ax=axes[r][1], fraction=0.03)
    if has_dem:
        fig.colorbar(sc, ax=axes[:, 0], fraction=0.03, label="particle speed (m/s)")
    for ax in axes[-1]:
        ax.set_xlabel("s (m)")
    return save(fig, run, "02_snapshots") + ("" if has_dem else "<p class=missing>dem.nc or its particle "
                                                                 "variables s, y, u, v, w are missing.</p>")


def sec_froude(run):
    s, y = grid(run)
    ds = "compare" if run.has("compare", "froude_sh") else "sh"
    fsh = "froude_sh" if ds == "compare" else "froude"
    t = run.time(ds)
    idx = snapshot_indices(t)
    cols = [("compare", "froude_dem", "DEM Fr (depth-averaged)"), (ds, fsh, "SH Fr")]
    fig, axes = plt.subplots(len(idx), 2, figsize=(11, 2.5 * len(idx) + 0.5), squeeze=False,
                             sharex=True, sharey=True, layout="constrained")
    missing = []
    for c, (name, v, label) in enumerate(cols):
        if not run.has(name, v):
            missing.append(f"{v} in {name}.nc")
            for r in range(len(idx)):
                axes[r][c].axis("off")
            continue
        tt = run.time(name)
        for r, i in enumerate(idx):
            j = nearest(tt, t[i])
            fr = run.var(name, v, j)
            hv = ("compare", "h_dem") if c == 0 else ("compare", "h_sh") if name == "compare" else ("sh", "h")
            if run.has(*hv):
                fr = np.where(run.var(hv[0], hv[1], j) > dry_depth(run), fr, np.nan)  # dry: grey
            pm = pmesh(axes[r][c], s, y, fr, cmap=froude_cmap(), vmin=1.0, vmax=8.0)
            map_axes(axes[r][c], run, s, y, f"{label}, t = {tt[j]:.2f} s (white: Fr < 1)")
        fig.colorbar(pm, ax=axes[:, c], fraction=0.03, extend="both")
    note = f"<p class=missing>Missing: {', '.join(missing)}.</p>" if missing else ""
    return save(fig, run, "03_froude") + note


def sec_discrepancy(run):
    s, y = grid(run)
    t = run.time("compare")
    idx = snapshot_indices(t)
    fields = [("dh", "dh = h_DEM - h_SH (mm)", 1e3), ("du", "du = u_DEM - u_SH (m/s)", 1.0),
              ("dfroude", "dFr = Fr_DEM - Fr_SH", 1.0)]
    fields = [f for f in fields if run.has("compare", f[0])]
    parts = []
    if fields:
        fig, axes = plt.subplots(len(idx), len(fields), figsize=(5.2 * len(fields), 2.5 * len(idx) + 0.5),
                                 squeeze=False, sharex=True, sharey=True, layout="constrained")
        for c, (v, label, scale) in enumerate(fields):
            data = [run.var("compare", v, i) * scale for i in idx]
            lim = max(np.nanmax(np.abs(d), initial=0) for d in data) or 1.0
            for r, i in enumerate(idx):
                pm = pmesh(axes[r][c], s, y, data[r], cmap="RdBu_r", vmin=-lim, vmax=lim)
                map_axes(axes[r][c], run, s, y, f"{label}, t = {t[i]:.2f} s")
            fig.colorbar(pm, ax=axes[:, c], fraction=0.03)
        parts.append(save(fig, run, "04_discrepancy"))
    else:
        parts.append("<p class=missing>compare.nc has none of dh, du, dfroude.</p>")
    parts.append(breakdown_maps(run, s, y))
    parts.append(breakdown_series(run, t))
    return "\n".join(parts)


def breakdown_maps(run, s, y):
    if not run.has("compare", "breakdown"):
        return "<p class=missing>Missing: breakdown in compare.nc.</p>"
    var = run.ds("compare").variables["breakdown"]
    masks = np.atleast_1d(getattr(var, "flag_masks", [1])).astype(int)
    names = str(getattr(var, "flag_meanings", "indicator")).split()
    bits = np.ma.filled(var[:], 0).astype(int)
    wet = None
    if run.has("compare", "h_sh"):
        wet = np.nanmax(run.var("compare", "h_sh"), axis=0) > 0
    fig, axes = plt.subplots(1, len(masks), figsize=(5.2 * len(masks), 2.6), squeeze=False,
                             layout="constrained")
    for k, m in enumerate(masks):
        frac = np.mean((bits & m) != 0, axis=0)
        if wet is not None:
            frac = np.where(wet | (frac > 0), frac, np.nan)
        pm = pmesh(axes[0][k], s, y, frac, cmap=ListedColormap(plt.get_cmap("Reds")(np.linspace(0.05, 1, 10))),
                   vmin=0, vmax=1)
        map_axes(axes[0][k], run, s, y, f"{names[k] if k < len(names) else m}: fraction of records firing")
        fig.colorbar(pm, ax=axes[0][k], fraction=0.03)
    return save(fig, run, "04_breakdown_map")


def breakdown_series(run, t):
    have = [v for v in ("breakdown_fraction_near_dam", "breakdown_fraction_far") if run.has("compare", v)]
    if not have:
        return "<p class=missing>Missing: breakdown_fraction_near_dam, breakdown_fraction_far in compare.nc.</p>"
    fig, ax = plt.subplots(figsize=(8, 3))
    for v in have:
        ax.plot(t, run.var("compare", v), label=v.replace("breakdown_fraction_", "").replace("_", " "))
    ax.set_xlabel("t (s)")
    ax.set_ylabel("fraction of wet cells flagged")
    ax.legend()
    return save(fig, run, "04_breakdown_fraction")


def sec_centreline(run):
    s, y = grid(run)
    j = nearest(y, 0.0)
    t = run.time("compare") if run.has("compare", "h_sh") else run.time("sh")
    idx = snapshot_indices(t)
    quantities = [("h", "h (mm)", 1e3), ("u", "u (m/s)", 1.0), ("froude", "Fr", 1.0)]
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    colors = plt.get_cmap("viridis")(np.linspace(0, 0.9, len(idx)))
    drawn = []
    for a, (q, label, scale) in enumerate(quantities):
        for model, style in (("dem", "-"), ("sh", "--")):
            name, v = "compare", f"{q}_{model}"
            if not run.has(name, v) and model == "sh" and run.has("sh", q):
                name, v = "sh", q
            if not run.has(name, v):
                continue
            tt = run.time(name)
            for c, i in enumerate(idx):
                k = nearest(tt, t[i])
                axes[a].plot(s, run.var(name, v, k)[j] * scale, style, color=colors[c],
                             label=f"{model.upper()} t = {tt[k]:.2f} s" if a == 0 else None)
            drawn.append(v)
        axes[a].set_ylabel(label)
        if "dam" in run.case:
            axes[a].axvspan(run.get("dam", "position"), run.get("dam", "position") + run.get("dam", "thickness"),
                            color="0.7")
    axes[2].axhline(1.0, color="k", lw=0.6)
    axes[2].set_xlabel("s (m)")
    axes[0].legend(fontsize=7, ncol=2)
    fig.suptitle(f"centre line y = {y[j]:.3f} m: DEM solid, SH dashed", fontsize=9)
    if not drawn:
        raise Missing("h_dem/h_sh, u_dem/u_sh, froude_dem/froude_sh in compare.nc")
    return save(fig, run, "05_centreline")


def station_moments(h, u, wet):
    """Records at which a station is wetted (h >= wet): its first arrival, its peak flux h u,
    and the last wetted record; [(label, index)], merged where they coincide."""
    w = [i for i in range(len(h)) if finite(h[i]) and h[i] >= wet]
    if not w:
        return []
    flux = [abs(h[i] * u[i]) if finite(u[i]) else 0.0 for i in w]
    out = {}
    for label, i in (("first arrival", w[0]), ("peak flux", w[int(np.argmax(flux))]), ("last wetted", w[-1])):
        out.setdefault(i, []).append(label)
    return [(", ".join(v), i) for i, v in sorted(out.items())]


def profile_alpha(rho, u):
    """alpha = sum(rho u^2) sum(rho) / (sum(rho u))^2 over the layers with data (docs/physics.md §4)."""
    ok = np.isfinite(rho) & np.isfinite(u) & (rho > 0)
    m, p = float(np.sum(rho[ok])), float(np.sum(rho[ok] * u[ok]))
    return float(np.sum(rho[ok] * u[ok] ** 2)) * m / (p * p) if ok.any() and p != 0 else float("nan")


def station_reason(run, sk, t_end):
    why = f"no DEM flow reached s = {sk:.3f} m on the centre line by t = {t_end:.2f} s"
    if "dam" in run.case:
        p, th = run.get("dam", "position", 0.65), run.get("dam", "thickness", 0.01)
        if p + th < sk <= p + th + run.get("compare", "shadow_length", 0.3):
            why += " (the station is in the dam's shadow: the dam splits the flow around it)"
        elif sk > p + th and finite(t_end):
            why += " (the front has not come this far)"
    return why


def sec_profiles(run):
    for v in ("profile_u", "station_s", "profile_n", "h_dem", "u_dem"):
        if not run.has("compare", v):
            raise Missing(f"{v} in compare.nc")
    st, t = run.var("compare", "station_s"), run.time("compare")
    s, y = grid(run)
    j = nearest(y, 0.0)
    ds = s[1] - s[0] if len(s) > 1 else 1.0
    wet = run.get("compare", "wet_depth", 0.001)
    min_speed = run.get("compare", "min_speed", 0.05)
    pu, pn = run.var("compare", "profile_u"), run.var("compare", "profile_n")
    rho = run.var("compare", "profile_density") if run.has("compare", "profile_density") else np.ones_like(pu)
    line = (slice(None), j, slice(None))  # the centre line, read alone (not the whole (time, y, s) field)
    hd, ud = run.var("compare", "h_dem", line), run.var("compare", "u_dem", line)
    alpha_f = run.var("compare", "alpha_dem", line) if run.has("compare", "alpha_dem") else None
    sh = run.has("compare", "u_sh", "h_sh")
    hs, us = (run.var("compare", "h_sh", line), run.var("compare", "u_sh", line)) if sh else (None, None)
    fig, axes = plt.subplots(1, len(st), figsize=(4 * len(st), 3.6), squeeze=False)
    rows, notes = [], []
    for k, sk in enumerate(st):
        ax, ks = axes[0][k], int(np.clip(np.floor(sk / ds), 0, len(s) - 1))  # the cell compare/ uses
        moments = station_moments(hd[:, ks], ud[:, ks], wet)
        ax.set_title(f"station s = {sk:.3f} m (SH plug dashed)", fontsize=9)
        if not moments:
            why = station_reason(run, sk, t[-1])
            ax.text(0.5, 0.5, why.replace(" (", "\n("), ha="center", va="center", wrap=True, fontsize=7,
                    transform=ax.transAxes)
            ax.set_xticks([]), ax.set_yticks([])
            rows.append((f"{sk:.3f}", "not wetted", f"up to {t[-1]:.2f}", "below the wet depth", "no flow", why,
                         "not compared"))
            continue
        colors = plt.get_cmap("viridis")(np.linspace(0, 0.9, len(moments)))
        for c, (label, i) in enumerate(moments):
            a = alpha_f[i, ks] if alpha_f is not None else float("nan")
            source = "compare.nc"
            if not finite(a):
                a, source = profile_alpha(rho[i, k], pu[i, k]), "from the profile"
            if finite(ud[i, ks]) and abs(ud[i, ks]) < min_speed:
                a_text = f"at rest (|u| < {min_speed:g} m/s)"
            else:
                a_text = f"{a:.3f} ({source})" if finite(a) else "undefined: no layer moves"
            ok = np.isfinite(pu[i, k]) & np.isfinite(pn[i, k])
            ax.plot(pu[i, k][ok], pn[i, k][ok] * 1e3, "-o", ms=2, color=colors[c], label=f"{label}, t = {t[i]:.2f} s")
            u_sh = "dry"
            if sh and finite(hs[i, ks]) and hs[i, ks] >= wet:
                ax.plot([us[i, ks]] * 2, [0, hs[i, ks] * 1e3], "--", color=colors[c])
                u_sh = f"{us[i, ks]:.3f}"
            rows.append((f"{sk:.3f}", label, f"{t[i]:.2f}", f"{1e3 * hd[i, ks]:.1f}", f"{ud[i, ks] + 0.0:.3f}".replace(
                "-0.000", "0.000"), a_text, u_sh))
        ax.set_xlabel("downslope velocity (m/s)")
        ax.set_ylabel("height above the bed (mm)")
        ax.legend(fontsize=6)
    if any(r[1] == "not wetted" for r in rows):
        notes.append("A station without flow says why in its panel and its row.")
    return save(fig, run, "06_velocity_profiles") + "<p>At each station (on the centre line) the DEM " \
        "velocity over the height above the bed at the records when the station is wetted " \
        f"(h ≥ compare.wet_depth = {wet:g} m): first arrival, peak flux h u, and the last wetted record " \
        "(after the dead zone has formed, in front of a dam). The Savage–Hutter plug (dashed) assumes " \
        "alpha = mean(u²)/mean(u)² = 1.</p>" + " ".join(f"<p>{n}</p>" for n in notes) + \
        table(rows, ["station s (m)", "moment", "t (s)", "h DEM (mm)", "u DEM (m/s)", "alpha (DEM)", "u SH (m/s)"])


def is_paper_case(run):
    c = run.case
    return (abs(c.get("chute", {}).get("inclination_deg", 0) - 40) < 1e-9 and "dam" in c
            and abs(c["dam"].get("position", 0) - 0.65) < 1e-9 and abs(c["dam"].get("height", 0) - 0.08) < 1e-9)


def sec_timeseries(run):
    t = run.time("compare")
    fig, axes = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    missing = []
    for v, style in (("front_s_dem", "-"), ("front_s_sh", "--")):
        if run.has("compare", v):
            axes[0].plot(t, run.var("compare", v), style, label=v.split("_")[-1].upper())
        else:
            missing.append(v)
    axes[0].set_ylabel("front position s (m)")
    m0 = released_mass(run)
    for v, style in (("mass_retained_dem", "-"), ("mass_retained_sh", "--")):
        if run.has("compare", v):
            axes[1].plot(t, 100 * run.var("compare", v) / m0, style, label=v.split("_")[-1].upper())
        else:
            missing.append(v)
    if is_paper_case(run):
        axes[1].axhline(100 * EXPERIMENT_RETAINED, color="r", lw=0.8, label="experiment 17.5 %")
    axes[1].set_ylabel("retained by the dam (% of released)")
    for v in ("l1_h", "l1_u"):
        if run.has("compare", v):
            axes[2].semilogy(t, np.maximum(run.var("compare", v), 1e-12), label=v)
        else:
            missing.append(v)
    axes[2].set_ylabel("L1 discrepancy")
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        if ax.lines:
            ax.legend(fontsize=8)
    note = f"<p class=missing>Missing in compare.nc: {', '.join(missing)}.</p>" if missing else ""
    return save(fig, run, "07_time_series") + note


def sec_deposits(run):
    s, y = grid(run)
    fig, ax = plt.subplots(figsize=(11, 3.6))
    drawn = []
    for model, color in (("dem", "tab:blue"), ("sh", "tab:red")):
        v = f"h_{model}"
        if run.has("compare", v):
            h = run.var("compare", v, len(run.time("compare")) - 1)
            pmesh(ax, s, y, np.where(h > 0, h * 1e3, np.nan), cmap="Blues" if model == "dem" else "Reds",
                       alpha=0.5)
            if np.nanmax(h, initial=0) > 1e-3:
                ax.contour(s, y, np.nan_to_num(h), levels=[1e-3], colors=color, linewidths=1.2)
            drawn.append(model.upper())
    if not drawn:
        raise Missing("h_dem, h_sh in compare.nc")
    map_axes(ax, run, s, y, "final deposits: DEM blue, SH red; contours at h = 1 mm")
    ax.set_xlabel("s (m)")
    return save(fig, run, "08_deposits") + runout_table(run)


def runout_table(run):
    """The run-out of both models and the deposit metrics, each value or the reason it has none."""
    met = scalar_attrs(run.ds("compare"))
    t_end = met.get("final_time", float("nan"))
    at = f"at t = {t_end:.2f} s" if finite(t_end) else "at the last record"
    rows = []
    if "runout_dem_p99" in met:
        n_rest = int(met.get("dem_particles_at_rest", 0))
        v = met["runout_dem_p99"]
        rows.append(("DEM run-out: 99th percentile of s of the particles at rest", "m",
                     f"{v:.3f} ({n_rest} particles at rest)" if finite(v) else
                     f"none: no particle at rest {at} (the flow has not stopped)"))
    else:
        rows.append(("DEM run-out: 99th percentile of s of the particles at rest", "m",
                     "not in compare.nc (written by a chuteflow compare older than this report)"))
    if "mass_left_chute_dem" in met:
        m0 = released_mass(run)
        v = met["mass_left_chute_dem"]
        rows.append(("DEM mass that left the chute (past its end or off its side)", "kg",
                     f"{v:.4g}" + (f" ({100 * v / m0:.1f} % of the released {m0:.3g} kg)" if finite(m0) and m0 > 0 else "")))
    for k, label in (("runout_dem", "DEM: largest s of a wetted cell (h ≥ compare.wet_depth)"),
                     ("runout_sh", "SH run-out: largest s of a wetted cell (h ≥ compare.wet_depth)")):
        if k in met:
            rows.append((label, "m", f"{met[k]:.3f}" if finite(met[k]) else f"none: no wetted cell {at}"))
    for k, label, unit in (("deposit_jaccard", "deposit overlap: cells wetted by both / by either", "1"),
                           ("protected_area_dem", "DEM dry area in the dam's shadow", "m²"),
                           ("protected_area_sh", "SH dry area in the dam's shadow", "m²"),
                           ("dam_shadow_area", "area of the dam's shadow (compare.shadow_length downstream)", "m²")):
        if k in met:
            rows.append((label, unit, f"{met[k]:.4g}" if finite(met[k]) else
                         ("none: no dam" if "dam" not in run.case else f"none: no wetted cell {at}")))
    return table(rows, ["metric " + at, "unit", "value"])


# Global attributes that are metrics: unit and one-line meaning (compare.nc's metrics_comment).
ATTRIBUTE_INFO = {
    "final_time": ("s", "time of the last compared record"),
    "runout_dem": ("m", "largest s of a cell the DEM deposit wets (h ≥ compare.wet_depth)"),
    "runout_sh": ("m", "largest s of a cell the SH deposit wets (h ≥ compare.wet_depth)"),
    "runout_dem_p99": ("m", "99th percentile of s of the DEM particles at rest (speed < output.rest_speed)",
                       "none: no particle at rest at the final time"),
    "dem_particles_at_rest": ("1", "DEM particles at rest at the final time"),
    "mass_left_chute_dem": ("kg", "DEM mass that left the chute (past its end or off its side)"),
    "deposit_jaccard": ("1", "cells wetted by both deposits over cells wetted by either"),
    "protected_area_dem": ("m²", "dry area of the DEM deposit in the dam's shadow"),
    "protected_area_sh": ("m²", "dry area of the SH deposit in the dam's shadow"),
    "dam_shadow_area": ("m²", "area of the dam's shadow (compare.shadow_length downstream, dam width across)"),
    "time_step": ("s", "time step of the solver"),
    "particle_count": ("1", "number of DEM particles released"),
    "bulk_density": ("kg/m³", "density × bulk_solid_fraction: the mass per volume of the SH depth"),
    "stop_time": ("s", "time of the run's last step (at rest, at output.end_time or interrupted: stop_reason)"),
    "wall_time": ("s", "wall time the run that computed the file spent"),
}
GROUPS = [("dem", "DEM"), ("sh", "Savage–Hutter"), ("compare", "Comparison of the two")]


def metric_rows(run):
    """{group: [(metric, value, unit, meaning)]}: the numeric global attributes and the final value
    of every time series of the three files; a compare.nc name ending in _dem or _sh goes to that
    model."""
    groups = {g: [] for g, _ in GROUPS}
    for name in ("dem", "sh", "compare"):
        if name not in run.files:
            continue
        ds = run.files[name]
        for k, v in scalar_attrs(ds).items():
            unit, meaning, *why = ATTRIBUTE_INFO.get(k, ("1", f"global attribute {k} of {name}.nc"))
            why = why[0] if why else ("none: no dam" if "dam" not in run.case else "undefined in the file")
            groups[group_of(name, k)].append((k, value_text(v, why), unit, meaning))
        if "time" not in ds.dimensions or len(ds.dimensions["time"]) == 0:
            continue
        t_end = float(np.ma.filled(ds.variables["time"][-1], np.nan)) if "time" in ds.variables else float("nan")
        for k, var in ds.variables.items():
            if var.dimensions != ("time",) or k == "time":
                continue
            v = float(np.ma.filled(np.ma.asarray(var[-1], dtype=float), np.nan))
            meaning = str(getattr(var, "long_name", k)) + (f", at t = {t_end:.2f} s" if finite(t_end) else ", final")
            groups[group_of(name, k)].append((k, value_text(v, "undefined at the final time (no wetted cell)"),
                                              str(getattr(var, "units", "1")), meaning))
    return groups


def group_of(name, k):
    if name != "compare":
        return name
    return pair_name(k)[1] or "compare"


def value_text(v, undefined):
    return fmt(v, undefined)


def sec_metrics(run):
    groups = metric_rows(run)
    if not any(groups.values()):
        raise Missing("scalar metrics (no dem.nc, sh.nc, compare.nc)")
    parts = []
    for g, title in GROUPS:
        rows = sorted(groups[g])
        parts.append(f"<h3>{title}</h3>" + (table(rows, ["metric", "value", "unit", "meaning"]) if rows else
                                            f"<p class=missing>No {title} metrics: {g}.nc is missing.</p>"))
    return "\n".join(parts)


def report(d, quiet, generator="chuteflow"):
    run = Run(d)
    builders = [sec_case, sec_snapshots, sec_froude, sec_discrepancy, sec_centreline, sec_profiles,
                sec_timeseries, sec_deposits, sec_impact, sec_closure, sec_metrics]
    body = [f"<h1>chuteflow report: {html.escape(str(run.case.get('name', os.path.basename(os.path.abspath(d)))))}</h1>",
            f"<p>{html.escape(str(run.case.get('description', '')))}</p><nav>" +
            "".join(f"<a href='#s{i + 1}'>{i + 1}. {t}</a>" for i, t in enumerate(SECTIONS)) + "</nav>"]
    missing = [f"{n}.nc" for n in ("dem", "sh", "compare") if n not in run.files]
    if missing:
        body.append(f"<p class=missing>Not found in {html.escape(d)}: {', '.join(missing)}.</p>")
    for k, (title, build) in enumerate(zip(SECTIONS, builders)):
        try:
            content = build(run)
        except Missing as e:
            content = f"<p class=missing>This section needs {html.escape(str(e))}, which is missing.</p>"
        except Exception as e:  # a broken file must not stop the other sections
            plt.close("all")
            content = f"<p class=missing>This section could not be drawn: {html.escape(repr(e))}</p>"
            if not quiet:
                traceback.print_exc()
        body.append(f"<section id='s{k + 1}'><h2>{k + 1}. {title}</h2>\n{content}</section>")
        if not quiet:
            print(f"report: section {k + 1}/{len(SECTIONS)} {title}", file=sys.stderr)
    try:
        write_html(os.path.join(d, "report.html"), "chuteflow report", "\n".join(body), generator)
    except OSError as e:
        print(f"error: cannot write {os.path.join(d, 'report.html')}: {e.strerror or e}", file=sys.stderr)
        return 3
    return 0


def main(argv):
    if len(argv) < 3 or argv[1] not in ("report", "summary", "closure"):
        print(__doc__, file=sys.stderr)
        return 2
    d, quiet, rest = argv[2], "--quiet" in argv[3:], argv[3:]
    generator = rest[rest.index("--generator") + 1] if "--generator" in rest[:-1] else "chuteflow"
    if not os.path.isdir(d):
        print(f"error: {d}: not a directory", file=sys.stderr)
        return 2
    if argv[1] == "closure":
        try:
            closure_figures(d)
        except Missing as e:
            print(f"error: the closure figures need {e}", file=sys.stderr)
            return 2
        return 0
    return report(d, quiet, generator) if argv[1] == "report" else summary(d, quiet, generator)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
