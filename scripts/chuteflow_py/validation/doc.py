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


def asked_end(r):
    """output.end_time of the case a run stored in its dem.nc, as text."""
    try:
        return N(float(tomllib.loads(r.ds("dem").getncattr("case"))["output"]["end_time"]))
    except (Missing, AttributeError, KeyError, ValueError, tomllib.TOMLDecodeError):
        return "n/a"


def dem_end(r):
    """The DEM's last time and why it ended there (dem.nc stop_reason), as text."""
    t = vm.safe(vm.end_time, r)
    try:
        ds = r.ds("dem")
        reason = ds.getncattr("stop_reason") if "stop_reason" in ds.ncattrs() else ""
    except (Missing, AttributeError):
        reason = ""
    why = {"at_rest": "at rest", "end_time": "its end time", "interrupted": "interrupted"}.get(reason, "")
    return f"{N(t)} s" + (f" ({why})" if why else "")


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
        L += [f"Frozen after the calibration (section 1), used unchanged by every other case: **mu_r = "
              f"{fz['rolling_friction']}** (`dem.rolling_friction` of the EPSD static rolling resistance; "
              f"{fz['method']}). " + paper_parameters(main), ""]
    sens, dams = c.sweep("stiffness"), c.sweep("dams_45P2")
    L += [f"End times asked: {asked_end(main)} s for the 40° P1 case and its calibration (the paper's "
          "last snapshot, Fig. 8e, shows the final deposit at 8.2 s), "
          f"{asked_end(dams[0][2]) if dams else 'n/a'} s for the 45° dams (Fig. 9 shows deposits "
          "without a time; the front stops and the overflow ends well before, section 2), "
          f"{asked_end(sens[0][2]) if sens else 'n/a'} s for the sensitivities (the time of the "
          "paper's sensitivity snapshots, Fig. 7). With `output.stop_at_rest` a DEM run ends before that "
          "once it is at rest (no particle faster than output.rest_speed for output.rest_hold_time): "
          f"the 40° P1 case at {dem_end(main)}; the 45° dams at "
          f"{', '.join(dem_end(r[2]) for r in dams) if dams else 'n/a'}; the sensitivities at "
          f"{', '.join(dem_end(r[2]) for r in sens) if sens else 'n/a'} (stiffness). Each run's rest check "
          "is in its section.", ""]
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
            f"phi/delta {g('material', 'internal_friction_deg')}°/{g('material', 'basal_friction_deg')}°, "
            f"k_n = {g('dem', 'normal_stiffness')}, k_s = {g('dem', 'shear_stiffness')} N/m, "
            f"e = {g('material', 'restitution')}, rolling "
            f"{g('dem', 'rolling')} with lambda = {g('dem', 'retarding_time')} s and n = {g('dem', 'rolling_exponent')}"
            f", rolling resistance {g('dem', 'rolling_resistance')} (the paper's: 2900, 4–6 mm, 1200 N/m, 0.75, "
            "lambda = 0.01 s, n in [0.5, 1]; it gives no friction angles and no rolling resistance).")


def calibration_table(c):
    grid = calibration_grid(c)
    if not grid:
        return [], ["No calibration/frozen.toml: the calibration did not finish."]
    pts = sorted((v[0], v[1] if math.isfinite(v[1]) else None, k) for k, v in grid.items())
    rows = [(k, f"{mu:g}", P(r, 2), P(vm.retained_percent(os.path.join(c.out, "calibration", k), "sh"), 2))
            for mu, r, k in pts]
    return pts, [table(["run", "mu_r", "DEM retained", "SH retained"], rows)]


def time_reaching(t, front, s):
    import numpy as np
    k = np.nonzero(front >= s)[0]
    return float(t[k[0]]) if len(k) else float("nan")


def section1(c):
    L = ["## " + SECTIONS[0], "", "### Calibration of the rolling friction mu_r", "",
         "Once, on this case, by the sweep `cases/sweeps/calibration_40P1.toml` over mu_r "
         "(`dem.rolling_friction` of the EPSD static rolling resistance, beside the paper's rolling constraint; "
         "its comments say why these values), every other parameter at the case's value. Why mu_r: "
         "docs/retained-mass.md, the investigation of what sets the retained mass — the measure of \"held back\" "
         "is not the cause, a static rolling resistance is; the friction angles are not (the campaign before this "
         "calibration, with the rolling constraint alone, held back 5.9–6.8 % over a 2 x 2 grid of phi 35/45° "
         "and delta 25/35°: they move it by less than a point), so phi/delta stay at the case's 35°/25°. "
         "The rule (`choose_rolling_friction` in scripts/chuteflow_py/validation/campaign.py, tested by "
         "`ctest -L validation`): the grid point nearest 17.5 % if within the paper's ±1.5 points; "
         "else mu_r interpolated linearly between the two neighbouring points that bracket 17.5 %; else the "
         "nearest point, flagged. The choice is written to calibration/frozen.toml and never revisited: every "
         "later case reads it.", ""]
    pts, tab = calibration_table(c)
    L += tab + [""]
    fz = c.frozen or {}
    if fz.get("between"):
        L += [f"Interpolated between {fz['between']}; the main case below is run with the interpolated value.", ""]
    if pts:
        figure(L, vf.calibration, pts, c.frozen, 17.5, caption="DEM retained mass of the calibration sweep")
    w = c.run("case1_40P1_h80")
    if w is None:
        return L + ["The main case did not run (case1_40P1_h80 missing)."]
    rd, rs = vm.retained_percent(w.dir), vm.retained_percent(w.dir, "sh")
    ke, tstop, dfront = vm.safe(vm.dem_rest, w, default=(float("nan"),) * 3)
    T = THRESHOLDS["retained"]
    L += ["### Retained mass and front", "",
          table(["", "paper", "DEM", "SH"],
                [("held back by the dam at the end", "17.5 % (experiment; paper's DEM ±1.5)", P(rd), P(rs)),
                 ("front reaches the dam face (s)", "—",
                  N(vm.safe(lambda: time_reaching(w.time("dem"), w.var("dem", "front_s"), w.get("dam", "position")))),
                  N(vm.safe(lambda: time_reaching(w.time("sh"), w.var("sh", "front_s"), w.get("dam", "position"))))),
                 ("final front s (m)", "—", N(vm.safe(lambda: float(w.var("dem", "front_s")[-1]))),
                  N(vm.safe(lambda: float(w.var("sh", "front_s")[-1]))))]), "",
          f"The DEM holds back {P(rd)} against the experiment's 17.5 %: it **{word(abs(rd - 17.5) <= T)}** "
          f"(threshold ±{T} points){retained_cause(c, rd, ke, w)}. The SH model holds back {P(rs)}: "
          f"it **{word(abs(rs - 17.5) <= T)}**{sh_retained_cause(w, rs)}. How the retained mass depends on "
          "the DEM's rolling model, the measure's region and rest speed: docs/retained-mass.md.",
          "", "The retained region starts at the cap's lower edge (docs/case-files.md). The DEM mass at rest "
          "in front of the dam counted from the cap's upper edge instead: "
          + P(vm.safe(vm.dem_rest_mass_from, w, w.get("release", "cap_position", 0.3095) -
                      w.get("release", "cap_radius", 0.1)))
          + " (if much larger than the retained mass, the dead zone reaches into the cap's footprint).",
          "", f"At rest at the end (t = {N(vm.safe(vm.end_time, w))} s)? DEM kinetic energy / peak = {N(ke)} "
          f"({'at rest' if ke < THRESHOLDS['rest'] else 'NOT at rest'}, threshold {THRESHOLDS['rest']}); the last "
          f"time it exceeded 1 % of its peak: {N(tstop)} s; the front moved {N(dfront)} m over the last 10 % of "
          "the run.", ""]
    figure(L, vf.retained_front, w, caption="held back by the dam and front position, DEM and SH")
    L += ["### Snapshots (Fig. 8)", ""]
    figure(L, vf.snapshots, w, [0.28, 0.56, 0.84, 1.8, 8.2], "1_snapshots",
           caption="DEM particles and SH depth at the paper's Fig. 8 times (those reached)")
    L += surface_velocity_text(w) + froude_text(w, 0.84, "1_froude", "Fig. 11a")
    return L


def dem_rolling(r):
    """(rolling_resistance, rolling_friction) of a run's stored DEM case."""
    case = vm.safe(lambda: tomllib.loads(r.ds("dem").getncattr("case")).get("dem", {}), default={})
    return case.get("rolling_resistance", "none"), case.get("rolling_friction", math.nan)


def retained_cause(c, rd, ke, w=None):
    """A likely cause when the DEM misses 17.5 %, from the calibration's record, the run's own
    retained-mass history and rolling model, and the rest check."""
    if not math.isfinite(rd) or abs(rd - 17.5) <= THRESHOLDS["retained"]:
        return ""
    if math.isfinite(ke) and ke >= THRESHOLDS["rest"]:
        return "; likely cause: the run ends before the deposit is at rest (below)"
    why = []
    method = (c.frozen or {}).get("method", "")
    grid = [v[1] for v in calibration_grid(c).values() if math.isfinite(v[1])]
    if "not bracketed" in method and grid:
        why.append(f"no point of the calibration sweep comes near 17.5 % and none brackets it: over the sweep "
                   f"mu_r moves the retained mass only between {P(min(grid))} and {P(max(grid))}, so the sweep "
                   "must be widened")
    elif "interpolated" in method:
        why.append("the retained mass is not linear in mu_r between the two bracketing points")
    peak = vm.safe(vm.retained_peak, w, default=(math.nan, math.nan)) if w is not None else (math.nan, math.nan)
    if math.isfinite(peak[0]) and peak[0] > rd + 1.0:
        kind, mu = dem_rolling(w)
        drains = (f"the dead zone held {P(peak[0])} at its fullest (t = {N(peak[1])} s) and drains to {P(rd)} "
                  "by the end: spheres on its flanks roll off round the dam's edges")
        why.append(drains + (", because the rolling constraint (P8) damps the spin by k_lambda^(dt/lambda) each "
                             "step but this run has no static rolling resistance (dem.rolling_resistance = "
                             "\"none\"), where angular sand interlocks and stays" if kind == "none" else
                             f", where the {kind} rolling resistance (mu_r = {mu}) lets them roll once their "
                             "torque exceeds mu_r R* F_n"))
    lam = {float(v.get("dem.retarding_time", "nan")): r for _, v, r in c.sweep("retarding_time")}
    if 0.001 in lam and 0.05 in lam:
        a, b = vm.retained_percent(lam[0.001].dir), vm.retained_percent(lam[0.05].dir)
        if math.isfinite(a) and math.isfinite(b):
            lead = ("the spin drag matters too" if a > b + 1.0 else
                    "a stronger spin drag does not change it much")
            why.append(f"{lead}: at the end of the lambda sweep (section 3) the dead zone holds {P(a)} with "
                       f"lambda = 0.001 s (50 times the drag) against {P(b)} with 0.05 s (lambda stays at the "
                       "paper's 0.01 s; mu_r is the calibrated parameter)")
    return ("; likely cause: " + "; ".join(why)) if why else ""


def sh_retained_cause(w, rs):
    """A likely cause when the SH misses 17.5 %, from its own retained-mass history."""
    if not math.isfinite(rs) or abs(rs - 17.5) <= THRESHOLDS["retained"]:
        return ""
    peak, tp = vm.safe(vm.retained_peak, w, "sh", default=(math.nan, math.nan))
    if not math.isfinite(peak):
        return ""
    if peak > rs + 1.0:
        return (f"; likely cause: its dead zone held {P(peak)} at its fullest (t = {N(tp)} s) and drains to "
                f"{P(rs)} round the dam's sides (docs/savage-hutter.md)")
    return (f"; likely cause: its dead zone never fills, it holds at most {P(peak)} (t = {N(tp)} s): the pile "
            "the static balance admits in front of the dam is not formed or not kept at rest (docs/savage-hutter.md)")


def calibration_grid(c):
    """{run: [mu_r, DEM retained %]} of calibration/frozen.toml (empty without it, or for an
    older file with another layout)."""
    p = os.path.join(c.out, "calibration", "frozen.toml")
    if not os.path.exists(p):
        return {}
    with open(p, "rb") as f:
        grid = tomllib.load(f).get("grid", {})
    return {k: v for k, v in grid.items() if isinstance(v, list) and len(v) == 2}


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
        return (" Likely cause: the rolling resistance frozen at 40° builds a dead zone that the 45° flow cannot "
                "override, or the run ended before the overflow (see its end time).")
    arrive = vm.safe(lambda: time_reaching(w.time("dem"), w.var("dem", "front_s"), w.get("dam", "position")))
    if math.isfinite(arrive) and math.isfinite(o99):
        return (f" Likely cause: the front reaches the dam at t = {N(arrive)} s and 99 % of the overflow has "
                f"passed by {N(o99)} s, during the first impact: the fast, dilute front of rolling spheres runs "
                "up the face and is thrown over the top, where the denser front of angular "
                "sand is slower and jams (the paper notes that the spheres' flow is more dispersive).")
    return " Likely cause: spheres roll over the dam's edge where angular sand jams."


def sh_heights(over):
    """Whether the SH's overflow follows the dam height as the DEM's does; over: [(label, od, os)]."""
    pts = [(lab, a, b) for lab, a, b in over if math.isfinite(a) and math.isfinite(b)]
    if len(pts) < 2:
        return []
    sd = max(a for _, a, _ in pts) - min(a for _, a, _ in pts)
    ss = max(b for _, _, b in pts) - min(b for _, _, b in pts)
    falls = all(y[2] <= x[2] + 0.05 for x, y in zip(pts, pts[1:]))  # labels in increasing height
    seq = " → ".join(P(b) for _, _, b in pts)
    return [f"- SH: the overflow {'falls with' if falls else 'does not fall steadily with'} the dam's height, "
            f"{seq} ({N(ss)} points from {pts[0][0]} to {pts[-1][0]}, the DEM {N(sd)}): "
            + ("the step sees the dam's height." if falls and ss >= 0.5 * sd else
               "the step hardly sees the dam's height.")
            + (" It sends more over the lowest dam than the DEM and less over the highest."
               if pts[0][2] > pts[0][1] and pts[-1][2] < pts[-1][1] else "")]


def section2(c):
    L = ["## " + SECTIONS[1], ""]
    rows, runs, over = [], [], []
    for name, values, w in c.sweep("dams_45P2"):
        label = f"{1e3 * float(values.get('dam.height', 'nan')):.0f} mm"
        od, t_over, over_series = vm.safe(lambda: vm.overflow_dem(w), default=(float("nan"), None, None))
        o99 = vm.safe(lambda: vm.settled_by(t_over, over_series)) if over_series is not None else float("nan")
        osh, t_sh, sh_series = vm.safe(lambda: vm.overflow_sh(w), default=(float("nan"), None, None))
        s99 = vm.safe(lambda: vm.settled_by(t_sh, sh_series)) if sh_series is not None else float("nan")
        ke, tstop, _ = vm.safe(vm.dem_rest, w, default=(float("nan"),) * 3)
        rows.append((label, P(od), N(o99), P(osh), N(s99), P(vm.retained_percent(w.dir)),
                     P(vm.retained_percent(w.dir, "sh")), N(vm.safe(vm.runout_p99, w)),
                     N(vm.safe(vm.attr, w, "runout_sh")), N(tstop), N(ke)))
        runs.append((label, w))
        over.append((label, w, od, o99, osh))
    if not runs:
        return L + ["No run of dams_45P2 finished."]
    L += [table(["dam", "over the top: DEM", "DEM 99 % of it by (s)", "over the top: SH", "SH 99 % of it by (s)",
                 "retained DEM", "retained SH", "run-out DEM p99 (m)", "run-out SH (m)",
                 "DEM last t with KE > 1 % peak (s)", "DEM KE end/peak"], rows), "",
          "Over the top: DEM the mass whose path crosses the dam's mid-plane within its width (particle paths "
          "between records), SH the mass through the downstream faces of the dam's footprint (`mass_over_dam` "
          "of sh.nc; the dam is a bed step of its true height, docs/savage-hutter.md), % of the released mass; "
          "the next columns are when each had reached 99 % of its final value. Run-out: DEM the 99th "
          "percentile of s of the particles at rest (slower than output.rest_speed; compare.nc "
          "runout_dem_p99), SH the largest s of a wetted cell.", ""]
    th = THRESHOLDS["overflow"]
    for label, w, od, o99, _ in over:
        expect = "stops the overflow" if label == "80 mm" else "does not stop it" if label == "20 mm" else None
        if expect is None or not math.isfinite(od):
            continue
        ok = (od < th) if label == "80 mm" else (od >= th)
        L.append(f"- {label}: the paper's DEM and experiment: the dam {expect}. This DEM: {P(od)} over the top "
                 f"(threshold {th} %): **{word(ok)}**." + ("" if ok else overflow_cause(label, w, o99)))
    L += sh_heights([(lab, od, osh) for lab, _, od, _, osh in over]) + [""]
    figure(L, vf.deposits, runs, caption="deposits at the end (Fig. 9), DEM and SH")
    figure(L, vf.overflow, runs, caption="mass over the dam top, DEM and SH")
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
