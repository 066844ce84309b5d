"""The force of the avalanche on the dam, from both models, against the two textbook design
estimates (report section "Impact on the dam"; docs/physics.md §6, docs/report.md).

Computed forces: dem.nc `dam_force_s` (the sum of the contact forces of the particles on the
dam, along s; `dam_force_y`, `dam_force_n` across and normal) and sh.nc `dam_force_s`, both in N
against time. Estimates from each model's depth h and speed u just upstream of the dam, averaged
over the dam's width (compare.nc `h_dem`, `u_dem`, `h_sh`, `u_sh`):

    hydrostatic   F_hs = w K rho_b g cos(zeta) h^2 / 2          h at the face (the last 2 cm)
    with dynamic  F_hd = w rho_b (K g cos(zeta) h^2 / 2 + h u^2)  h, u of the arriving flow
                                                                (10 to 2 cm upstream)

rho_b = material.density x material.bulk_solid_fraction (the density behind both models' h), K = 1.
"""
import math

import numpy as np

from .page import table
from .plotting import plt, save
from .rundata import Missing, finite, grid

G = 9.81  # m/s2, as in the solvers (docs/physics.md §1)
APPROACH = (0.10, 0.02)  # m: the arriving flow, the cells from 10 cm to 2 cm upstream of the face
FACE = (0.02, 0.0)  # m: the material against the face, the last 2 cm
K_DESIGN = 1.0


def design_forces(h, u, rho_b, width, k, g_cos):
    """(hydrostatic, hydrostatic + dynamic) force on a wall of width w, N (docs/physics.md §6)."""
    h, u = np.asarray(h, float), np.asarray(u, float)
    hs = width * k * rho_b * g_cos * h * h / 2.0
    return hs, hs + width * rho_b * h * u * u


def earth_pressure(phi_deg, delta_deg):
    """(K_act, K_pass) along s (docs/physics.md §3); NaN when delta > phi."""
    phi, delta = math.radians(phi_deg), math.radians(delta_deg)
    root = 1.0 - math.cos(phi) ** 2 / math.cos(delta) ** 2
    if root < 0:
        return float("nan"), float("nan")
    sec2 = 1.0 / math.cos(phi) ** 2
    return 2 * sec2 * (1 - math.sqrt(root)) - 1, 2 * sec2 * (1 + math.sqrt(root)) - 1


def inclination_at(run, s):
    z0 = math.radians(run.get("chute", "inclination_deg", 40.0))
    l1, l2 = run.get("chute", "upper_length", 0.9335), run.get("chute", "transition_length", 0.1465)
    return z0 if s < l1 else z0 * max(0.0, 1 - (s - l1) / max(l2, 1e-12)) if s < l1 + l2 else 0.0


def upstream_cells(run, band):
    """(s-indices, y-indices) of the cells band = (from, to) metres upstream of the dam's face,
    within its width."""
    s, y = grid(run)
    face, w = run.get("dam", "position", 0.65), run.get("dam", "width", 0.16)
    ds = s[1] - s[0] if len(s) > 1 else 1.0
    iy = np.nonzero(np.abs(y) <= w / 2)[0]
    if len(iy) == 0:
        iy = np.array([int(np.argmin(np.abs(y)))])
    # Cells wholly upstream of the face (their downstream edge s + ds/2 at most the face).
    i_s = np.nonzero((s >= face - band[0]) & (s + ds / 2 <= face - band[1] + 1e-12))[0]
    if len(i_s) == 0:  # a coarse grid: the last cell before the face
        i_s = np.array([max(0, int(np.searchsorted(s + ds / 2, face + 1e-12)) - 1)])
    return i_s, iy


def upstream_state(run, model, band=APPROACH):
    """t, mean depth h (dry cells count 0) and depth-weighted speed u in a band upstream."""
    hv, uv = f"h_{model}", f"u_{model}"
    if not run.has("compare", hv, uv):
        raise Missing(f"{hv}, {uv} in compare.nc")
    i_s, iy = upstream_cells(run, band)
    band_cells = (slice(None), iy, i_s)  # read the band alone, not the whole (time, y, s) field
    h = run.var("compare", hv, band_cells)
    u = run.var("compare", uv, band_cells)
    h = np.where(np.isfinite(h) & (h > 0), h, 0.0)
    u = np.where(np.isfinite(u), u, 0.0)
    hsum = h.sum(axis=(1, 2))
    ubar = np.divide((h * u).sum(axis=(1, 2)), hsum, out=np.zeros_like(hsum), where=hsum > 0)
    return run.time("compare"), h.mean(axis=(1, 2)), ubar


def computed_force(run, model):
    """(t, F along s) from the model's file, or (None, reason)."""
    if model not in run.files:
        return None, f"{model}.nc not found"
    if not run.has(model, "dam_force_s"):
        who = "the DEM" if model == "dem" else "the SH solver"
        return None, f"{model}.nc has no dam_force_s ({who} that wrote it does not compute the force on the dam)"
    return (run.time(model), run.var(model, "dam_force_s")), ""


def speed(u):
    return f"{u:.2f}" if abs(u) >= 0.005 else "0.00"


def newtons(f):
    return f"{f:.3g} N" if abs(f) >= 1e-6 else "0 N"


def at(t, i):
    return f" at t = {t[i]:.2f} s"


def sec_impact(run):
    if not run.files:
        raise Missing("dem.nc, sh.nc and compare.nc")
    if "dam" not in run.case:
        return "<p>The case has no dam: there is no force on a dam to show.</p>"
    rho_b = run.get("material", "density", 2900.0) * run.get("material", "bulk_solid_fraction", 0.6)
    width = run.get("dam", "width", 0.16)
    g_cos = G * math.cos(inclination_at(run, run.get("dam", "position", 0.65)))
    k_act, k_pass = earth_pressure(run.get("material", "internal_friction_deg", 35.0),
                                   run.get("material", "basal_friction_deg", 25.0))
    min_speed = run.get("compare", "min_speed", 0.05)
    fig, ax = plt.subplots(figsize=(9, 4))
    cols, notes = {}, []
    for model, color, label in (("dem", "tab:blue", "DEM"), ("sh", "tab:red", "SH")):
        col = {}
        force, why = computed_force(run, model)
        if force is None:
            col["peak"] = col["final"] = f"not available: {why}"
            notes.append(f"{label}: {why}.")
        else:
            t, f = force
            ok = np.isfinite(f)
            if ok.any():
                ax.plot(t[ok], f[ok], "-", color=color, lw=1.6, label=f"{label}: computed force along s")
                i = int(np.nanargmax(f))
                col["peak"] = newtons(f[i]) + at(t, i)
                col["final"] = newtons(f[ok][-1]) + at(t[ok], -1)
            else:
                why = f"{model}.nc's dam_force_s holds no value (the solver that wrote it does not compute it)"
                col["peak"] = col["final"] = f"not available: {why}"
                notes.append(f"{label}: {why}.")
        try:
            t, h, u = upstream_state(run, model, APPROACH)
            _, h_face, u_face = upstream_state(run, model, FACE)
        except Missing as e:
            col["h"] = col["hs"] = col["hd"] = f"not available: {e} is missing"
            cols[label] = col
            continue
        hs = design_forces(h_face, u_face, rho_b, width, K_DESIGN, g_cos)[0]
        hd = design_forces(h, u, rho_b, width, K_DESIGN, g_cos)[1]
        ax.plot(t, hs, ":", color=color, label=f"{label}: hydrostatic estimate (depth at the face)")
        ax.plot(t, hd, "--", color=color, label=f"{label}: hydrostatic + dynamic estimate (arriving flow)")
        j = int(np.argmax(hd))
        col["h"] = f"{1e3 * h_face[-1]:.1f} mm, u = {speed(u_face[-1])} m/s" + at(t, -1)
        col["hs"] = newtons(hs[-1]) + at(t, -1)
        col["hd"] = newtons(hd[j]) + at(t, j) + f" (h = {1e3 * h[j]:.1f} mm, u = {speed(u[j])} m/s)"
        col["state"] = ("at rest (static)" if abs(u_face[-1]) < min_speed
                        else f"still moving (u = {speed(u_face[-1])} m/s)")
        cols[label] = col
    ax.set_xlabel("t (s)")
    ax.set_ylabel("force on the dam along s (N)")
    ax.axhline(0, color="0.6", lw=0.6)
    if ax.lines:
        ax.legend(fontsize=7)
    ax.set_title(f"force on the dam (width {1e3 * width:.0f} mm): computed (solid) and design estimates", fontsize=9)
    rows = []
    for key, label in (("peak", "computed force: peak"), ("final", "computed force: final"),
                       ("state", "material against the face at the end"),
                       ("h", "depth and speed against the face (last 2 cm), final"),
                       ("hs", "hydrostatic estimate w K ρ_b g cos ζ h²/2 from the depth at the face, final"),
                       ("hd", "hydrostatic + dynamic estimate w ρ_b (K g cos ζ h²/2 + h u²) from the arriving flow "
                              "(10 to 2 cm upstream), peak")):
        rows.append((label, cols.get("DEM", {}).get(key, "not available"), cols.get("SH", {}).get(key, "not available")))
    text = (f"<p>Estimates from each model's mean depth h and depth-weighted speed u across the dam's width "
            f"w = {width:g} m: of the arriving flow {100 * APPROACH[0]:.0f} to {100 * APPROACH[1]:.0f} cm upstream "
            f"of the face (the dynamic estimate), and of the material in the last {100 * FACE[0]:.0f} cm against "
            f"the face (the hydrostatic one); ρ_b = {rho_b:.0f} kg/m³ (material.density × material.bulk_solid_fraction), "
            f"g cos ζ = {g_cos:.2f} m/s² and K = {K_DESIGN:g}")
    if finite(k_act):
        text += (f"; the Savage–Hutter earth pressure coefficients of this material, K_act = {k_act:.2f} and "
                 f"K_pass = {k_pass:.2f}, scale the hydrostatic part by that factor")
    text += ". The final force is static only once the flow in front of the dam has stopped.</p>"
    notes_html = "".join(f"<p class=missing>{n}</p>" for n in notes)
    return save(fig, run, "09_dam_force") + text + notes_html + table(rows, ["quantity", "DEM", "SH"])
