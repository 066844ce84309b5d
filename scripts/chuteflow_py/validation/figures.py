"""Figures of docs/validation.md (matplotlib, from the run directories' files). Each function
draws one PNG into the document's figure folder and returns its file name; a missing file or
variable raises rundata.Missing, which the document turns into a sentence."""
import os

import numpy as np

from ..plotting import dem_top, froude_cmap, map_axes, plt, pmesh
from ..rundata import Missing, dry_depth, grid, nearest
from . import measure as vm

FIG_DIR = None  # set by doc.write
DPI = 80


def save(fig, name):
    os.makedirs(FIG_DIR, exist_ok=True)
    path = os.path.join(FIG_DIR, name + ".png")
    tmp = path + f".tmp{os.getpid()}.png"
    fig.savefig(tmp, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)
    return os.path.basename(FIG_DIR) + "/" + name + ".png"


def calibration(points, frozen, target):
    """points: [(mu_r, DEM retained %, run)] of the calibration sweep."""
    fig, ax = plt.subplots(figsize=(6, 3.6))
    row = sorted((p for p in points if p[1] is not None), key=lambda p: p[0])
    ax.plot([p[0] for p in row], [p[1] for p in row], "ko-", label="DEM, calibration sweep")
    ax.axhspan(target - 1.5, target + 1.5, color="r", alpha=0.15, label="experiment 17.5 % ± 1.5")
    ax.axhline(target, color="r", lw=0.8)
    if frozen:
        ax.axvline(frozen["rolling_friction"], color="k", ls=":", label="frozen mu_r")
    ax.set_xlabel("rolling friction mu_r (dem.rolling_friction)")
    ax.set_ylabel("DEM retained at the end (% of released)")
    ax.legend(fontsize=8)
    return save(fig, "1_calibration")


def retained_front(r):
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.6), layout="constrained")
    for model, st in (("dem", "k-"), ("sh", "--")):
        if r.has(model, "mass_retained"):
            axes[0].plot(*vm.retained_series(r, model), st, label=model.upper())
        if r.has(model, "front_s"):
            axes[1].plot(r.time(model), r.var(model, "front_s"), st, label=model.upper())
    axes[0].axhline(17.5, color="r", lw=0.8, label="experiment 17.5 %")
    axes[0].set_ylabel("held back by the dam (% of released)")
    axes[1].axhline(r.get("dam", "position", 0.65), color="0.5", lw=0.8, label="dam face")
    axes[1].set_ylabel("front position s (m)")
    for ax in axes:
        ax.set_xlabel("t (s)")
        ax.legend(fontsize=8)
    return save(fig, "1_retained_front")


def snapshots(r, times, name):
    s, y = grid(r)
    t_sh, t_dem = r.time("sh"), r.time("dem")
    times = [t for t in times if t <= t_sh[-1] + 1e-9] or [t_sh[-1]]
    fig, axes = plt.subplots(len(times), 2, figsize=(11, 2.3 * len(times) + 0.4), squeeze=False, sharex=True,
                             sharey=True, layout="constrained")
    for k, t in enumerate(times):
        i, j = nearest(t_sh, t), nearest(t_dem, t)
        sc = dem_top(axes[k][0], r, j)
        map_axes(axes[k][0], r, s, y, f"DEM particles, t = {t_dem[j]:.2f} s")
        h = r.var("sh", "h", i)
        pm = pmesh(axes[k][1], s, y, np.where(h > dry_depth(r), 1e3 * h, np.nan), cmap="magma_r", vmin=0)
        map_axes(axes[k][1], r, s, y, f"SH depth h (mm), t = {t_sh[i]:.2f} s")
        fig.colorbar(pm, ax=axes[k][1], fraction=0.03)
    fig.colorbar(sc, ax=axes[:, 0], fraction=0.03, label="speed (m/s)")
    return save(fig, name)


def field_pair(r, times, left, right, label, name, cmap="viridis", vmin=0.0, vmax=None, froude=False):
    s, y = grid(r)
    t = r.time("compare")
    times = [x for x in times if x <= t[-1] + 1e-9] or [t[-1]]
    fig, axes = plt.subplots(len(times), 2, figsize=(11, 2.3 * len(times) + 0.4), squeeze=False, sharex=True,
                             sharey=True, layout="constrained")
    for k, tt in enumerate(times):
        i = nearest(t, tt)
        for c, (f, title) in enumerate((left, right)):
            z = f(i)
            pm = pmesh(axes[k][c], s, y, z, cmap=froude_cmap() if froude else cmap, vmin=vmin, vmax=vmax)
            map_axes(axes[k][c], r, s, y, f"{title}, t = {t[i]:.2f} s")
        fig.colorbar(pm, ax=axes[k][1], fraction=0.03, label=label, extend="both" if froude else "neither")
    return save(fig, name)


def surface_velocity(r, times):
    wet = r.get("compare", "wet_depth", 1e-3)

    def dem(i):
        return r.var("compare", "u_surface_dem", i)

    def sh(i):
        u, v, h = (r.var("compare", n, i) for n in ("u_sh", "v_sh", "h_sh"))
        return np.where(h >= wet, np.hypot(u, v), np.nan)
    return field_pair(r, times, (dem, "DEM surface-layer u"), (sh, "SH |U|"), "m/s", "1_surface_velocity",
                      vmax=4.0)


def froude(r, t, name):
    wet = r.get("compare", "wet_depth", 1e-3)

    def dem(i):
        return r.var("compare", "froude_surface_dem", i)

    def sh(i):
        return np.where(r.var("compare", "h_sh", i) >= wet, r.var("compare", "froude_sh", i), np.nan)
    return field_pair(r, [t], (dem, "DEM Fr (surface velocity, P10)"), (sh, "SH Fr"), "Fr (white < 1)", name,
                      vmin=1.0, vmax=8.0, froude=True)


def deposits(runs):
    """Final DEM particles and SH depth, one row per dam height."""
    fig, axes = plt.subplots(len(runs), 2, figsize=(11, 2.3 * len(runs) + 0.4), squeeze=False, sharex=True,
                             sharey=True, layout="constrained")
    for k, (label, r) in enumerate(runs):
        s, y = grid(r)
        sc = dem_top(axes[k][0], r, -1)
        map_axes(axes[k][0], r, s, y, f"{label}: DEM at t = {r.time('dem')[-1]:.2f} s")
        h = r.var("sh", "h", -1)
        pm = pmesh(axes[k][1], s, y, np.where(h > dry_depth(r), 1e3 * h, np.nan), cmap="magma_r", vmin=0)
        map_axes(axes[k][1], r, s, y, f"{label}: SH h (mm) at t = {r.time('sh')[-1]:.2f} s")
        fig.colorbar(pm, ax=axes[k][1], fraction=0.03)
    fig.colorbar(sc, ax=axes[:, 0], fraction=0.03, label="speed (m/s)")
    return save(fig, "2_deposits")


def overflow(runs):
    """runs: [(label, Run)]: the mass over the dam top against time, DEM and SH."""
    fig, ax = plt.subplots(figsize=(8, 3.6))
    for k, (label, r) in enumerate(runs):
        col = f"C{k}"
        _, t, m = vm.overflow_dem(r)
        ax.plot(t, m, "-", color=col, label=f"{label} DEM")
        _, t, m = vm.overflow_sh(r)
        ax.plot(t, m, "--", color=col, label=f"{label} SH")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("over the dam top (% of released)")
    ax.legend(fontsize=7, ncol=2)
    return save(fig, "2_overflow")


def side_view(r, t, name):
    """The DEM velocity over depth at the stations (paper Fig. 12), the SH plug beside it."""
    st = r.var("compare", "station_s")
    fig, axes = plt.subplots(1, len(st), figsize=(2.6 * len(st), 3.2), sharey=True, squeeze=False)
    i = nearest(r.time("compare"), t)
    y0 = nearest(r.var("compare", "y"), 0.0)
    s = r.var("compare", "s")
    for k, sk in enumerate(st):
        n, u, rho = vm.profile(r, k, t)
        ok = np.isfinite(u) & (np.nan_to_num(rho) > 0)
        ax = axes[0][k]
        ax.plot(u[ok], 1e3 * n[ok], "o-", ms=3, label="DEM layers")
        j = nearest(s, sk)
        ush, hsh = r.var("compare", "u_sh", i)[y0, j], r.var("compare", "h_sh", i)[y0, j]
        if np.isfinite(ush) and hsh > 0:
            ax.plot([ush, ush], [0, 1e3 * hsh], "r--", label="SH plug")
        ax.set_title(f"s = {sk:.2f} m", fontsize=9)
        ax.set_xlabel("u (m/s)")
    axes[0][0].set_ylabel("n (mm)")
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{r.case.get('name', '')}, t = {r.time('compare')[i]:.2f} s", fontsize=9)
    return save(fig, name)


def breakdown(r, times, name):
    s, y = grid(r)
    t = r.time("compare")
    fig, axes = plt.subplots(1, len(times), figsize=(4.2 * len(times), 2.6), squeeze=False, layout="constrained")
    for k, tt in enumerate(times):
        i = nearest(t, tt)
        b = r.var("compare", "breakdown", i)
        wet = (np.nan_to_num(r.var("compare", "h_dem", i)) >= r.get("compare", "wet_depth", 1e-3)) | \
            (np.nan_to_num(r.var("compare", "h_sh", i)) >= r.get("compare", "wet_depth", 1e-3))
        z = np.where(wet, np.nan_to_num(b), np.nan)
        pm = pmesh(axes[0][k], s, y, z, cmap="tab20b", vmin=-0.5, vmax=15.5)
        map_axes(axes[0][k], r, s, y, f"breakdown bits, t = {t[i]:.2f} s")
    fig.colorbar(pm, ax=axes[0][-1], fraction=0.03, label="1 alpha, 2 Pi, 4 depth, 8 w/u")
    return save(fig, name)


def centreline(r, t, name):
    fig, axes = plt.subplots(2, 1, figsize=(8, 4.6), sharex=True)
    for ax, v, lab in ((axes[0], "alpha_dem", "shape factor alpha"), (axes[1], "pressure_ratio_dem", "Pi")):
        s, z = vm.centreline(r, v, t)
        ax.plot(s, z, "k.-", ms=2)
        ax.axhline(1.0, color="r", lw=0.8)
        ax.axvline(r.get("dam", "position", np.nan), color="0.5", lw=0.8)
        ax.set_ylabel(lab)
    axes[1].set_xlabel("s (m) along y = 0 (grey: dam face; red: the SH assumption)")
    axes[0].set_title(f"{r.case.get('name', '')}, t = {r.time('compare')[nearest(r.time('compare'), t)]:.2f} s",
                      fontsize=9)
    return save(fig, name)


def obstacles(r, t, name):
    """h along y = 0 near the dam: the DEM and SH with the dam as a bed step."""
    fig, ax = plt.subplots(figsize=(8, 3.2))
    s, hd = vm.centreline(r, "h_dem", t)
    ax.plot(s, 1e3 * hd, "k-", label="DEM")
    ax.plot(s, 1e3 * vm.centreline(r, "h_sh", t)[1], "--", label="SH")
    p = r.get("dam", "position", np.nan)
    ax.axvspan(p, p + r.get("dam", "thickness", 0.01), color="0.6")
    ax.set_xlim(p - 0.35, p + 0.3)
    ax.set_xlabel("s (m), y = 0")
    ax.set_ylabel("h (mm)")
    ax.legend(fontsize=8)
    ax.set_title(f"{r.case.get('name', '')}, t = {r.time('compare')[nearest(r.time('compare'), t)]:.2f} s",
                 fontsize=9)
    return save(fig, name)


def sensitivity(label, runs, name):
    """runs: [(value label, Run)]: front position and kinetic energy against time."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4), layout="constrained")
    for k, (v, r) in enumerate(runs):
        axes[0].plot(r.time("dem"), r.var("dem", "front_s"), color=f"C{k}", label=f"{label} = {v}")
        axes[1].semilogy(r.time("dem"), np.maximum(r.var("dem", "kinetic_energy"), 1e-12), color=f"C{k}")
    axes[0].set_ylabel("DEM front s (m)")
    axes[1].set_ylabel("DEM kinetic energy (J)")
    for ax in axes:
        ax.set_xlabel("t (s)")
    axes[0].legend(fontsize=8)
    return save(fig, name)


__all__ = ["Missing"]
