"""docs/validation.md from the files of a validation campaign (scripts/validate-paper).

Every number is read from a file the campaign wrote (dem.nc, sh.nc, compare.nc,
run_times.toml, calibration/frozen.toml, campaign_time.toml); a missing piece gives a sentence
saying what is missing. The verdicts ("agrees", "disagrees") come from the thresholds in
THRESHOLDS, printed at the top of the document."""
import math
import os
import time
import tomllib

from . import doc_sections as s2
from .doc_closure import section7
from . import figures as vf
from . import measure as vm
from ..rundata import Missing
from .campaign import sweep_run_dirs
from .doc_common import SECTIONS, THRESHOLD_TEXT, THRESHOLDS, N, P, figure, table, word


class Ctx:
    def __init__(self, out, frozen, smoke):
        self.out, self.frozen, self.smoke = out, frozen, smoke
        self.missing = []

    def run(self, *parts):
        d = os.path.join(self.out, *parts)
        if not os.path.exists(os.path.join(d, "dem.nc")) and not os.path.exists(os.path.join(d, "sh.nc")):
            self.missing.append(os.path.relpath(d, self.out))
            return None
        return vm.run(d)

    def sweep(self, name):
        """(run name, values, Run) of a sweep's finished runs (sweep_runs.toml)."""
        out = []
        for n, v, st in sweep_run_dirs(os.path.join(self.out, name)):
            r = self.run(name, n) if st == "done" else None
            if r is not None:
                out.append((n, v, r))
        if not out:
            self.missing.append(name)
        return out


def header(c, steps, failed):
    ct = {}
    p = os.path.join(c.out, "campaign_time.toml")
    if os.path.exists(p):
        with open(p, "rb") as f:
            ct = tomllib.load(f)
    secs = ct.get("wall_seconds", float("nan"))
    src = ""
    main = c.run("case1_40P1_h80")
    if main is not None and "dem" in main.files:
        src = main.ds("dem").getncattr("source")
    L = ["# Validation: chuteflow against the paper", "",
         f"**Campaign run time: {secs / 3600:.2f} h** ({secs:.0f} s of wall time over {ct.get('invocations', 0)} "
         f"invocation(s) of `scripts/validate-paper`, last finished {ct.get('finished', '?')}; this page "
         f"written {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {src}).", ""]
    if c.smoke:
        L += ["> **SMOKE RUN** (`--smoke`: 200 particles, 0.3 s, two points per sweep, a coarse SH grid). "
              "It proves that every path of the script works; its numbers say nothing about the physics.", ""]
    L += ["Regenerate: `scripts/validate-paper --out runs/validation` (finished runs are reused; "
          "`--doc-only` only redraws this page). Every number below is read from a file that run wrote "
          f"under `{os.path.basename(c.out)}/`: dem.nc, sh.nc, compare.nc, run_times.toml of each run, "
          "calibration/frozen.toml, campaign_time.toml.", ""]
    if c.frozen:
        fz = c.frozen
        L += [f"Frozen after the calibration (section 1), used unchanged by every other case: **phi = "
              f"{fz['internal_friction_deg']}°, delta = {fz['basal_friction_deg']}°** ({fz['method']}). "
              + paper_parameters(main), ""]
    sens, dams = c.sweep("stiffness"), c.sweep("dams_45P2")
    L += [f"End times: {N(vm.safe(vm.end_time, main))} s for the 40° P1 case and its calibration (the paper's "
          "last snapshot, Fig. 8e, shows the final deposit at 8.2 s), "
          f"{N(vm.safe(vm.end_time, dams[0][2])) if dams else 'n/a'} s for the 45° dams (Fig. 9 shows deposits "
          "without a time; the front stops and the overflow ends well before, section 2), "
          f"{N(vm.safe(vm.end_time, sens[0][2])) if sens else 'n/a'} s for the sensitivities (the time of the "
          "paper's sensitivity snapshots, Fig. 7). Shorter ends than 8.2 s are what the campaign affords on two "
          "cores; each run's rest check is in its section.", ""]
    L += ["Verdicts (\"agrees\" / \"disagrees\") use these thresholds, fixed before the runs:", ""]
    L += [f"- {THRESHOLD_TEXT[k]}: {v}" for k, v in THRESHOLDS.items()] + [""]
    if failed:
        L += [f"Steps that did not finish in the last invocation: {', '.join(failed)}.", ""]
    return L


def paper_parameters(r):
    """The other parameters, as the main run's stored case has them (the paper's values)."""
    if r is None or "dem" not in r.files:
        return ""
    case = tomllib.loads(r.ds("dem").getncattr("case"))  # compare.nc's case has no [dem]

    def g(sec, key, default=None):
        return case.get(sec, {}).get(key, default)
    return (f"The other parameters, from the main run's stored case: density {g('material', 'density')} kg/m3, "
            f"diameters {1e3 * g('material', 'diameter_min', 0):g}–{1e3 * g('material', 'diameter_max', 0):g} mm, "
            f"k_n = {g('dem', 'normal_stiffness')}, k_s = {g('dem', 'shear_stiffness')} N/m, "
            f"e = {g('material', 'restitution')}, rolling "
            f"{g('dem', 'rolling')} with lambda = {g('dem', 'retarding_time')} s and n = {g('dem', 'rolling_exponent')}"
            f" (the paper's: 2900, 4–6 mm, 1200 N/m, 0.75, lambda = 0.01 s, n in [0.5, 1]).")


def calibration_table(c):
    p = os.path.join(c.out, "calibration", "frozen.toml")
    if not os.path.exists(p):
        return [], ["No calibration/frozen.toml: the calibration did not finish."]
    with open(p, "rb") as f:
        fz = tomllib.load(f)
    pts = [(v[0], v[1], v[2] if math.isfinite(v[2]) else None, k) for k, v in fz.get("grid", {}).items()]
    rows = [(k, phi, d, P(r, 2), P(vm.retained_percent(os.path.join(c.out, "calibration", k), "sh"), 2))
            for phi, d, r, k in pts]
    return pts, [table(["run", "phi (deg)", "delta (deg)", "DEM retained", "SH retained"], rows)]


def time_reaching(t, front, s):
    import numpy as np
    k = np.nonzero(front >= s)[0]
    return float(t[k[0]]) if len(k) else float("nan")


def section1(c):
    L = ["## " + SECTIONS[0], "", "### Calibration of phi and delta", "",
         "Once, on this case, by the sweep `cases/sweeps/calibration_40P1.toml` (a 2 x 2 grid of phi and delta; "
         "its comments say why), every other parameter at the paper's value. The rule "
         "(`choose_friction` in scripts/chuteflow_py/validation/campaign.py, tested by `ctest -L validation`): the grid point "
         "nearest 17.5 % if within the paper's ±1.5 points; else delta interpolated linearly between the two "
         "points of one phi that bracket 17.5 %; else the nearest point, flagged. The choice is written to "
         "calibration/frozen.toml and never revisited: every later case reads it.", ""]
    pts, tab = calibration_table(c)
    L += tab + [""]
    if pts:
        figure(L, vf.calibration, pts, c.frozen, 17.5, caption="DEM retained mass of the calibration grid")
    w, tp = c.run("case1_40P1_h80"), c.run("case1_40P1_h80_topography")
    if w is None:
        return L + ["The main case did not run (case1_40P1_h80 missing)."]
    rd, rs = vm.retained_percent(w.dir), vm.retained_percent(w.dir, "sh")
    rt = vm.retained_percent(tp.dir, "sh") if tp else float("nan")
    ke, tstop, dfront = vm.safe(vm.dem_rest, w, default=(float("nan"),) * 3)
    T = THRESHOLDS["retained"]
    L += ["### Retained mass and front", "",
          table(["", "paper", "DEM", "SH (wall)", "SH (topography)"],
                [("held back by the dam at the end", "17.5 % (experiment; paper's DEM ±1.5)", P(rd), P(rs), P(rt)),
                 ("front reaches the dam face (s)", "—",
                  N(vm.safe(lambda: time_reaching(w.time("dem"), w.var("dem", "front_s"), w.get("dam", "position")))),
                  N(vm.safe(lambda: time_reaching(w.time("sh"), w.var("sh", "front_s"), w.get("dam", "position")))),
                  N(vm.safe(lambda: time_reaching(tp.time("sh"), tp.var("sh", "front_s"), tp.get("dam", "position"))))
                  if tp else "n/a"),
                 ("final front s (m)", "—", N(vm.safe(lambda: float(w.var("dem", "front_s")[-1]))),
                  N(vm.safe(lambda: float(w.var("sh", "front_s")[-1]))),
                  N(vm.safe(lambda: float(tp.var("sh", "front_s")[-1]))) if tp else "n/a")]), "",
          f"The DEM holds back {P(rd)} against the experiment's 17.5 %: it **{word(abs(rd - 17.5) <= T)}** "
          f"(threshold ±{T} points){retained_cause(c, rd, ke, w)}. The SH model holds back {P(rs)} (wall) and "
          f"{P(rt)} (topography): "
          f"it **{word(abs(rs - 17.5) <= T)}**" + ("" if abs(rs - 17.5) <= T else
                                                    "; likely cause: with delta below the incline angle a "
                                                    "Coulomb continuum cannot rest on the slope, and its dead zone "
                                                    "is only as long as the shock in front of the dam") + ".",
          "", "The retained region starts at the cap's lower edge (docs/case-files.md). The DEM mass at rest "
          "in front of the dam counted from the cap's upper edge instead: "
          + P(vm.safe(vm.dem_rest_mass_from, w, w.get("release", "cap_position", 0.3095) -
                      w.get("release", "cap_radius", 0.1)))
          + " (if much larger than the retained mass, the dead zone reaches into the cap's footprint).",
          "", f"At rest at the end (t = {N(vm.safe(vm.end_time, w))} s)? DEM kinetic energy / peak = {N(ke)} "
          f"({'at rest' if ke < THRESHOLDS['rest'] else 'NOT at rest'}, threshold {THRESHOLDS['rest']}); the last "
          f"time it exceeded 1 % of its peak: {N(tstop)} s; the front moved {N(dfront)} m over the last 10 % of "
          "the run.", ""]
    figure(L, vf.retained_front, w, tp, caption="held back by the dam and front position, DEM and SH")
    L += ["### Snapshots (Fig. 8)", ""]
    figure(L, vf.snapshots, w, [0.28, 0.56, 0.84, 1.8, 8.2], "1_snapshots",
           caption="DEM particles and SH depth at the paper's Fig. 8 times (those reached)")
    L += surface_velocity_text(w) + froude_text(w, 0.84, "1_froude", "Fig. 11a")
    return L


def retained_cause(c, rd, ke, w=None):
    """A likely cause when the DEM misses 17.5 %, from the calibration's record, the run's own
    retained-mass history and the rest check."""
    if not math.isfinite(rd) or abs(rd - 17.5) <= THRESHOLDS["retained"]:
        return ""
    if math.isfinite(ke) and ke >= THRESHOLDS["rest"]:
        return "; likely cause: the run ends before the deposit is at rest (below)"
    why = []
    method = (c.frozen or {}).get("method", "")
    grid = vm.safe(lambda: [v[2] for v in calibration_grid(c).values() if math.isfinite(v[2])], default=[])
    if "not bracketed" in method and grid:
        why.append(f"no point of the calibration grid comes near 17.5 % and none brackets it: over the whole "
                   f"grid the friction angles move the retained mass only between {P(min(grid))} and "
                   f"{P(max(grid))}, so phi and delta are not what limits it")
    elif "interpolated" in method:
        why.append("the retained mass is not linear in delta between the two grid points")
    peak = vm.safe(vm.retained_peak, w, default=(math.nan, math.nan)) if w is not None else (math.nan, math.nan)
    if math.isfinite(peak[0]) and peak[0] > rd + 1.0:
        why.append(f"the dead zone held {P(peak[0])} at its fullest (t = {N(peak[1])} s) and drains to {P(rd)} "
                   "by the end: spheres on its flanks keep rolling off round the dam's edges, because the "
                   "rolling constraint (P8) damps the spin by k_lambda^(dt/lambda) each step but gives no "
                   "static rolling resistance, where angular sand interlocks and stays")
    lam = {float(v.get("dem.retarding_time", "nan")): r for _, v, r in c.sweep("retarding_time")}
    if 0.001 in lam and 0.05 in lam:
        a, b = vm.retained_percent(lam[0.001].dir), vm.retained_percent(lam[0.05].dir)
        if math.isfinite(a) and math.isfinite(b):
            lead = ("the spin drag is what matters" if a > b + 1.0 else
                    "a stronger spin drag does not change it much either")
            near = abs(a - 17.5) <= THRESHOLDS["retained"]
            why.append(f"{lead}: at the end of the lambda sweep (section 3) the dead zone holds {P(a)} with "
                       f"lambda = 0.001 s (50 times the drag) against {P(b)} with 0.05 s"
                       + (" — within the 3 points of the experiment, so the dispersion parameter lambda, not "
                          "the friction, is what a calibration of this DEM would have to move; the issue keeps "
                          "lambda at the paper's 0.01 s, and so does this campaign" if near else ""))
    return ("; likely cause: " + "; ".join(why)) if why else ""


def calibration_grid(c):
    p = os.path.join(c.out, "calibration", "frozen.toml")
    if not os.path.exists(p):
        return {}
    with open(p, "rb") as f:
        return tomllib.load(f).get("grid", {})


def surface_velocity_text(w):
    import numpy as np
    L = ["### Surface velocities (Fig. 10, t = 0.38 and 0.66 s)", ""]
    rows = []
    for t in (0.38, 0.66):
        def one(t=t):
            i = vm.nearest(w.time("compare"), t)
            ud = w.var("compare", "u_surface_dem", i)
            h = w.var("compare", "h_sh", i)
            us = np.where(h >= w.get("compare", "wet_depth", 1e-3),
                          np.hypot(w.var("compare", "u_sh", i), w.var("compare", "v_sh", i)), np.nan)
            return (N(float(w.time("compare")[i])), N(float(np.nanmax(ud))), N(float(np.nanmean(ud))),
                    N(float(np.nanmax(us))), N(float(np.nanmean(us))))
        rows.append(vm.safe(one, default=(N(t), "n/a", "n/a", "n/a", "n/a")))
    L += [table(["t (s)", "DEM surface u max (m/s)", "DEM mean", "SH |U| max", "SH mean"], rows), "",
          "The paper shows Fig. 10 as velocity maps without numbers; the maps below are to be compared "
          "with it by eye (the dead zone in front of the dam grows between the two times, the stream splits "
          "into two branches).", ""]
    figure(L, vf.surface_velocity, w, [0.38, 0.66], caption="DEM surface-layer velocity against SH speed")
    return L


def froude_text(r, t, name, fig_name, expect_subcritical=True):
    fd = vm.safe(vm.subcritical_fraction, r, "froude_surface_dem", t)
    fs = vm.safe(vm.subcritical_fraction, r, "froude_sh", t)
    th = THRESHOLDS["subcritical"]
    tt = vm.safe(lambda: float(r.time("compare")[vm.nearest(r.time("compare"), t)]))
    L = [f"### Froude number ({fig_name})", "",
         f"Fraction of the wetted cells within 0.1 m upstream of the dam face (|y| <= dam width / 2) with "
         f"Fr < 1 at t = {N(tt)} s: DEM {N(fd)}, SH {N(fs)} (subcritical: more than {th} of the cells). "
         + ("The paper: subcritical in front of the 80 mm dam (dead zone). " if expect_subcritical else
            "The paper: the low dam cannot dissipate enough energy, the Froude number stays high. ")
         + f"DEM: {'subcritical' if fd > th else 'not subcritical'}, **{word((fd > th) == expect_subcritical)}**; "
         f"SH: {'subcritical' if fs > th else 'not subcritical'}, **{word((fs > th) == expect_subcritical)}**.", ""]
    figure(L, vf.froude, r, t, name, caption=f"Froude number ({fig_name}); white: Fr < 1, grey: dry")
    return L


def overflow_cause(label, w, o99):
    """A likely cause when a dam's overflow verdict disagrees, from the run's own timing."""
    if label == "20 mm":
        return (" Likely cause: the friction frozen at 40° builds a dead zone that the 45° flow cannot "
                "override, or the run ended before the overflow (see its end time).")
    arrive = vm.safe(lambda: time_reaching(w.time("dem"), w.var("dem", "front_s"), w.get("dam", "position")))
    if math.isfinite(arrive) and math.isfinite(o99):
        return (f" Likely cause: the front reaches the dam at t = {N(arrive)} s and 99 % of the overflow has "
                f"passed by {N(o99)} s, during the first impact: the fast, dilute front of rolling spheres runs "
                "up the face and is thrown over the top, where the denser front of angular "
                "sand is slower and jams (the paper notes that the spheres' flow is more dispersive).")
    return " Likely cause: spheres roll over the dam's edge where angular sand jams."


def sh_wall_heights(runs):
    """Whether the SH wall obstacle's final depth differs between the dam heights at all."""
    import numpy as np
    hs = [vm.safe(lambda r=r: np.nan_to_num(np.asarray(r.var("sh", "h", -1), dtype=float)), default=None)
          for _, r in runs]
    hs = [h for h in hs if h is not None]
    if len(hs) < 2 or any(h.shape != hs[0].shape for h in hs):
        return []
    d = max(float(np.max(np.abs(h - hs[0]))) for h in hs[1:])
    if d < 1e-6:
        return ["- SH (wall): the final depth is the same for every dam height (largest difference "
                f"{d:.2g} m): the wall treatment makes the dam's cells solid whatever its height, so it cannot "
                "tell a 20 mm dam from an 80 mm one; the topography treatment can (section 5)."]
    return [f"- SH (wall): the final depths of the dam heights differ by up to {1e3 * d:.3g} mm."]


def section2(c):
    L = ["## " + SECTIONS[1], ""]
    rows, runs, over = [], [], []
    for name, values, w in c.sweep("dams_45P2"):
        label = f"{1e3 * float(values.get('dam.height', 'nan')):.0f} mm"
        tp = c.run("dams_45P2_topography", name)
        od, t_over, over_series = vm.safe(lambda: vm.overflow_dem(w), default=(float("nan"), None, None))
        o99 = vm.safe(lambda: vm.settled_by(t_over, over_series)) if over_series is not None else float("nan")
        ow = vm.safe(lambda: vm.overflow_sh(w)[0])
        ot = vm.safe(lambda: vm.overflow_sh(tp)[0]) if tp else float("nan")
        ke, tstop, _ = vm.safe(vm.dem_rest, w, default=(float("nan"),) * 3)
        rows.append((label, P(od), N(o99), P(ow), P(ot), P(vm.retained_percent(w.dir)),
                     P(vm.retained_percent(w.dir, "sh")), N(vm.safe(vm.runout_p99, w)),
                     N(vm.safe(vm.attr, w, "runout_sh")), N(tstop), N(ke)))
        runs.append((label, w))
        over.append((label, w, tp, od, o99))
    if not runs:
        return L + ["No run of dams_45P2 finished."]
    L += [table(["dam", "over the top: DEM", "DEM 99 % of it by (s)", "SH wall", "SH topography", "retained DEM",
                 "retained SH", "run-out DEM p99 (m)", "run-out SH (m)", "DEM last t with KE > 1 % peak (s)",
                 "DEM KE end/peak"], rows), "",
          "Over the top: the mass whose path crosses the dam's mid-plane within its width (DEM: particle "
          "paths between records; SH: h u over the dam's cell column, integrated in time), % of the released "
          "mass; the next column is when the DEM's had reached 99 % of its final value. Run-out: DEM the 99th "
          "percentile of the particles' s, SH the largest s of a wetted cell.", ""]
    th = THRESHOLDS["overflow"]
    for label, w, _, od, o99 in over:
        expect = "stops the overflow" if label == "80 mm" else "does not stop it" if label == "20 mm" else None
        if expect is None or not math.isfinite(od):
            continue
        ok = (od < th) if label == "80 mm" else (od >= th)
        L.append(f"- {label}: the paper's DEM and experiment: the dam {expect}. This DEM: {P(od)} over the top "
                 f"(threshold {th} %): **{word(ok)}**." + ("" if ok else overflow_cause(label, w, o99)))
    L += sh_wall_heights(runs) + [""]
    figure(L, vf.deposits, runs, caption="deposits at the end (Fig. 9), DEM and SH (wall)")
    figure(L, vf.overflow, [(lab, w, tp) for lab, w, tp, _, _ in over], caption="mass over the dam top")
    low = [w for lab, w, _, _, _ in over if lab == "20 mm"]
    if low:
        L += froude_text(low[0], 0.66, "2_froude_20mm", "Fig. 11b, 20 mm dam", expect_subcritical=False)
        L += ["### Side view (Fig. 12b, 20 mm dam)", ""]
        figure(L, vf.side_view, low[0], 0.66, "2_side_20mm", caption="DEM velocity over depth at the stations")
    return L


def disagreements(lines):
    """The verdict sentences that disagree, collected for the summary at the end."""
    return [x.lstrip("- ") for x in lines if "**disagrees**" in x]


def write(out, doc_dir, smoke=False, steps=None, frozen=None, failed=()):
    """Write doc_dir/validation.md and doc_dir/validation/*.png from the campaign in `out`."""
    vf.FIG_DIR = os.path.join(doc_dir, "validation")
    c = Ctx(out, frozen, smoke)
    body = []
    for f in (section1, section2, s2.section3, s2.section4, s2.section5, s2.section6, section7):
        try:
            body += f(c)
        except (Missing, KeyError, IndexError, ValueError) as e:
            body += [f"(this section stopped: {e})", ""]
    dis = disagreements(body)
    tail = ["## Where this code disagrees with the paper", ""]
    tail += [f"- {x}" for x in dis] if dis else ["Nowhere, by the thresholds above."]
    if c.missing:
        tail += ["", "Runs missing when this page was written: " + ", ".join(sorted(set(c.missing))) + "."]
    lines = header(c, steps, list(failed)) + body + tail
    os.makedirs(doc_dir, exist_ok=True)
    path = os.path.join(doc_dir, "validation.md")
    with open(path + ".tmp", "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(path + ".tmp", path)
    return path
