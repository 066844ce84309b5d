"""Section 7 of docs/validation.md: the closure learnt from the DEM (docs/closure.md). The main
case and the 45° P2 80 mm case, each run by `paired --closure`: its DEM beside the SH run with
the case's friction and the one with the Pouliquen-Forterre law fitted to the DEM. The numbers
are those of the report's section "Rheology or depth-averaging?" (chuteflow_py.closure)."""
import os
import re

from ..closure import SUB, comparison, read_fit, verdict
from ..rundata import Missing, Run, fmt
from .doc_common import SECTIONS, table

CASES = [("40° P1 80 mm", "case1_40P1_h80"), ("45° P2 80 mm", "closure_45P2_h80")]


def case_lines(label, r):
    second = Run(os.path.join(r.dir, SUB))
    if "compare" not in second.files:
        raise Missing(f"{os.path.join(r.dir, SUB)}/compare.nc")
    f = read_fit(r.dir)
    c = comparison(r, second)
    t_end = float(r.time("compare")[-1])
    rows = [(k, unit, fmt(dem, "—"), fmt(a), fmt(b)) for k, (unit, dem, a, b) in c.items()]
    lower = 100 * (1 - f["rms_law"] / f["rms_constant"])
    law = (f"Fitted law: delta1 = {f['pouliquen_delta1_deg']:.2f}°, delta2 = {f['pouliquen_delta2_deg']:.2f}°, "
           f"beta = {f['pouliquen_beta']:.4g}{' (held: the cells at rest fix no L)' if f['beta_fixed'] > 0.5 else ''}, "
           f"L = {f['pouliquen_L']:.4g} m, Gamma = {f['pouliquen_gamma']:.3g}; RMS residual against the DEM's mu_eff "
           f"{f['rms_law']:.4f}, best constant mu = {f['mu_constant']:.3f}: {f['rms_constant']:.4f} "
           f"({lower:.1f} % lower with the law). Measured K: {fmt(f['k_extension'])} in extension (SH K_act "
           f"{f['k_active']:.3f}), {fmt(f['k_compression'])} in compression (K_pass {f['k_passive']:.3f}); "
           f"alpha {fmt(f['alpha_mean'])}, Pi {fmt(f['pressure_ratio_mean'])}.")
    text = re.sub(r"<[^>]+>", "", verdict(c)).replace("What the closure does not remove.",
                                                      "**What the closure does not remove.**")
    phi, delta = r.get("material", "internal_friction_deg"), r.get("material", "basal_friction_deg")
    return [f"### {label} (t = 0 to {t_end:.1f} s; phi = {fmt(phi)}°, delta = {fmt(delta)}°, SH friction "
            f"{r.get('sh', 'friction', 'coulomb')})", "",
            table(["metric", "unit", "DEM", "SH, case friction", "SH, fitted closure"], rows), "", law, "", text, ""]


def section7(c):
    L = ["## " + SECTIONS[6], "", "One DEM, two Savage–Hutter runs: the case's friction and the Pouliquen–Forterre "
         "law fitted to the DEM's basal friction (`chuteflow paired --closure`, docs/closure.md). The fitted law "
         "changes the rheology; what remains between the second SH run and the DEM is the depth-averaging.", ""]
    if c.smoke:
        return L + ["Not in the smoke campaign: its runs are too small to fit a closure.", ""]
    for label, name in CASES:
        r = c.run(name)
        if r is None:
            L += [f"{label}: the run `{name}` is missing.", ""]
            continue
        try:
            L += case_lines(label, r)
        except (Missing, KeyError, IndexError, ValueError) as e:
            L += [f"{label}: no closure ({e}).", ""]
    return L
