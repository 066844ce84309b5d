"""Sections 3-6 of docs/validation.md (sensitivities, breakdown, obstacle treatments, cost);
see doc.py for the conventions (every number from a run's files, thresholds stated)."""
import math
import os
import tomllib

import numpy as np

from . import figures as vf
from . import measure as vm
from .doc_common import PAPER_HOURS, PAPER_PARTICLES, PAPER_STEP, SECTIONS, THRESHOLDS, N, P, figure, table, word

SENS = [("stiffness", "dem.normal_stiffness", "k_n (N/m)"), ("rolling_exponent", "dem.rolling_exponent", "n"),
        ("retarding_time", "dem.retarding_time", "lambda (s)")]


def sens_rows(runs, key):
    out = []
    for _, v, r in runs:
        ke, tstop, _ = vm.safe(vm.dem_rest, r, default=(math.nan,) * 3)
        out.append(dict(value=float(v.get(key, "nan")), run=r, retained=vm.retained_percent(r.dir),
                        runout=vm.safe(vm.runout_p99, r), isolated=vm.safe(vm.isolated_fraction, r),
                        tstop=tstop, ke=ke))
    return sorted(out, key=lambda x: x["value"])


def sens_table(rows, label):
    head = [label, "retained DEM", "run-out p99 (m)", "grains with <= 1 contact", "last t with KE > 1 % peak (s)",
            "KE end/peak"]
    return table(head, [(f"{x['value']:g}", P(x["retained"]), N(x["runout"]), N(x["isolated"]), N(x["tstop"]),
                         N(x["ke"])) for x in rows])


def verdict_stiffness(rows):
    ro = [x["runout"] for x in rows if math.isfinite(x["runout"])]
    re = [x["retained"] for x in rows if math.isfinite(x["retained"])]
    if len(ro) < 2:
        return "Too few finished runs for a verdict."
    spread = (max(ro) - min(ro)) / np.mean(ro)
    rspread = max(re) - min(re) if re else math.nan
    ok = spread <= THRESHOLDS["runout_change"] and rspread <= THRESHOLDS["retained_change"]
    soft, stiff = rows[0], rows[-1]
    cause = (f" Likely cause: a stiffer contact is shorter, so fewer grains touch at a time in the stream (grains "
             f"with at most one contact: {N(soft['isolated'])} at {soft['value']:g} N/m, {N(stiff['isolated'])} "
             f"at {stiff['value']:g} N/m); the more dispersed stream runs a little further.")
    return (f"Paper: 500–10,000 N/m changes little. Here the run-out spreads by {100 * spread:.2f} % and the "
            f"retained mass by {N(rspread)} points over k_n = {soft['value']:g}–{stiff['value']:g} N/m "
            f"(thresholds {100 * THRESHOLDS['runout_change']:.0f} %, {THRESHOLDS['retained_change']} points): "
            f"**{word(ok)}**." + ("" if ok else cause))


def verdict_pair(rows, low, high, what):
    lo = [x for x in rows if abs(x["value"] - low) < 1e-12]
    hi = [x for x in rows if abs(x["value"] - high) < 1e-12]
    if not lo or not hi:
        return f"The runs {low} and {high} are not both there: no verdict."
    a, b = lo[0], hi[0]
    if what == "n":
        earlier = b["tstop"] < a["tstop"]
        sharper = b["isolated"] < a["isolated"]
        return (f"Paper (Fig. 6): n = 4 stops earlier and with sharper borders than n = 0. Here the flow's kinetic "
                f"energy last exceeds 1 % of its peak at {N(b['tstop'])} s (n = 4) against {N(a['tstop'])} s "
                f"(n = 0): **{word(earlier)}**; grains with at most one contact (strays at the borders) "
                f"{N(b['isolated'])} against {N(a['isolated'])}: **{word(sharper)}**."
                + ("" if earlier and sharper else " Likely cause: the end of the kinetic energy's tail is set by "
                   "the last strays rolling out on the run-out floor with a single contact, and for c = 1 "
                   "k_lambda = 1/(1 + 1^n) = 1/2 whatever n; n changes the drag only on grains with two or more "
                   "contacts (the dense body, which holds more in front of the dam with n = 4)."))
    disp = a["isolated"] < b["isolated"]  # a: lambda 0.001 (sharp), b: 0.05 (dispersive)
    longer = b["runout"] > a["runout"]
    return (f"Paper (Fig. 7): lambda = 0.05 s is dispersive with a longer run-out, 0.001 s sharp with a shorter "
            f"one. Here grains with at most one contact: {N(b['isolated'])} (0.05 s) against {N(a['isolated'])} "
            f"(0.001 s): **{word(disp)}**; run-out {N(b['runout'])} m against {N(a['runout'])} m: "
            f"**{word(longer)}**." + ("" if disp and longer else " Likely cause: the run-out is set by the basal "
                                      "friction delta as much as by rolling."))


def section3(c):
    L = ["## " + SECTIONS[2], ""]
    for name, key, label in SENS:
        runs = c.sweep(name)
        L += [f"### {label.split(' ')[0]}: sweep `{name}`", ""]
        if not runs:
            L += [f"No run of {name} finished.", ""]
            continue
        rows = sens_rows(runs, key)
        L += [sens_table(rows, label), ""]
        if name == "stiffness":
            L.append(verdict_stiffness(rows))
        elif name == "rolling_exponent":
            L.append(verdict_pair(rows, 0.0, 4.0, "n"))
        else:
            L.append(verdict_pair(rows, 0.001, 0.05, "lambda"))
        L.append("")
        figure(L, vf.sensitivity, label.split(" ")[0], [(f"{x['value']:g}", x["run"]) for x in rows], "3_" + name,
               caption=f"{name}: DEM front and kinetic energy")
    return L


def main_cases(c):
    out = []
    w = c.run("case1_40P1_h80")
    if w is not None:
        out.append(("40° P1 80 mm", "1", w))
    for _, v, r in c.sweep("dams_45P2"):
        h = f"{1e3 * float(v.get('dam.height', 'nan')):.0f}"
        out.append((f"45° P2 {h} mm", "45_" + h, r))
    return out


def three_times(r):
    t = r.time("compare")
    return sorted({float(t[vm.nearest(t, x)]) for x in (0.38, 0.84, float(t[-1]))})


def section4(c):
    L = ["## " + SECTIONS[3], "", "Breakdown bits (docs/compare.md): 1 shape factor |alpha - 1| > 0.1, "
         "2 pressure ratio |Pi - 1| > 0.2, 4 depth discrepancy, 8 normal velocity |w|/|u| > 0.1. Fractions "
         "are of the wetted cells, near the dam = within compare.near_dam_distance (0.1 m) of its footprint, "
         "averaged over the records where defined.", ""]
    rows, verdicts, figs = [], [], []
    for label, tag, r in main_cases(c):
        near, far = vm.safe(vm.breakdown_near_far, r, default=(math.nan, math.nan))
        a_far, a_dam = (vm.safe(lambda o=o: vm.profile_alpha(r, vm.station_index(r, o), 0.66)) for o in (-0.2, -0.01))
        at_dam = vm.safe(lambda: vm.profile_speeds(r, vm.station_index(r, -0.01), 0.66), default=(0, math.nan, math.nan))
        rows.append((label, N(near), N(far), N(near / far if far > 0 else math.nan), N(a_far), N(a_dam)))
        ok = near > far + THRESHOLDS["near_far"]
        verdicts.append(f"- {label}: breakdown fraction near the dam {N(near)} against {N(far)} far from it "
                        "(the paper: the depth-integrated model has its limits at the obstacle; threshold near > "
                        f"far + {THRESHOLDS['near_far']}): **{word(ok)}**"
                        + ("" if ok else "; likely cause: far from the dam the dilute front and the margins break "
                           "the assumptions as well, which the fraction counts alike") + ". "
                        + profile_verdict(a_far, a_dam, at_dam, r.get("compare", "min_speed", 0.05)))
        figure(figs, vf.breakdown, r, vm.safe(three_times, r, default=[0.0]), f"4_breakdown_{tag}",
               caption=f"{label}: breakdown bits at three times")
        figure(figs, vf.centreline, r, 0.66, f"4_centreline_{tag}", caption=f"{label}: alpha and Pi along y = 0")
        figure(figs, vf.side_view, r, 0.66, f"4_side_{tag}",
               caption=f"{label}: velocity over depth at the stations (Fig. 12); the first is 0.2 m upstream")
    L += [table(["case", "breakdown near dam", "far", "ratio", "alpha 0.2 m upstream (t 0.66 s)",
                 "alpha at the dam face"], rows), ""] + verdicts + [""]
    return L + figs


def profile_verdict(a_far, a_dam, at_dam, min_speed):
    th = THRESHOLDS["alpha"]
    layers, mean, top = at_dam
    if math.isfinite(a_far) and not math.isfinite(a_dam) and layers >= 2 and top >= min_speed:
        ok = abs(a_far - 1) <= th
        return (f"Velocity over depth (paper Fig. 12: uniform away from the dam, not at it): alpha {N(a_far)} "
                f"0.2 m upstream; 0.01 m in front of the dam face a dead zone under a moving top layer (mean "
                f"speed {N(mean)} m/s, fastest layer {N(top)} m/s over {layers} layers; alpha undefined below "
                f"a mean of {min_speed} m/s): not uniform there: **{word(ok)}**"
                + ("" if ok else "; likely cause: 0.2 m upstream the flow is still the thin sheared sheet "
                   "leaving the cap") + ".")
    if not (math.isfinite(a_far) and math.isfinite(a_dam)):
        return ("Velocity profile: a station column was empty or at rest at 0.66 s "
                f"(in front of the dam: {layers} layers, fastest {N(top)} m/s), no verdict.")
    ok = abs(a_far - 1) <= th < abs(a_dam - 1)
    cause = ""
    if not ok and abs(a_far - 1) > th:
        cause = "; likely cause: 0.2 m upstream the flow is still the thin sheared sheet leaving the cap"
    elif not ok:
        cause = "; likely cause: at 0.66 s the dead zone in front of the dam has not yet formed at the station"
    return (f"Velocity over depth (paper Fig. 12: uniform away from the dam, not at it): alpha {N(a_far)} "
            f"0.2 m upstream, {N(a_dam)} 0.01 m in front of the dam face (uniform: |alpha - 1| <= {th}): "
            f"**{word(ok)}**{cause}.")


def section5(c):
    L = ["## " + SECTIONS[4], "", "The SH model has one treatment of the dam, in both schemes (`sh.obstacle = "
         "\"wall\"`, `\"topography\"` naming the same): the footprint is a bed step of the dam's height, "
         "thickness and width, discretised by hydrostatic reconstruction (docs/savage-hutter.md, with its tests: "
         "lake at rest against the dam, reflection, overtopping). Here the same DEM against it, case by case. "
         "L1(h) = sum |h_DEM - h_SH| / sum max(h_DEM, h_SH) over the wetted cells, averaged over the records; "
         "near = within 0.1 m of the dam footprint.", ""]
    rows, lines, figs = [], [], []
    th = THRESHOLDS["sh_overflow"]
    for label, tag, r in main_cases(c):
        near, far = vm.safe(vm.near_dam_l1, r), vm.safe(vm.near_dam_l1, r, False)
        od, osh = vm.safe(lambda: vm.overflow_dem(r)[0]), vm.safe(lambda: vm.overflow_sh(r)[0])
        rd, rs = vm.retained_percent(r.dir), vm.retained_percent(r.dir, "sh")
        rows.append((label, N(near), N(far), P(rd), P(rs), P(od), P(osh)))
        if not (math.isfinite(od) and math.isfinite(osh)):
            continue
        how = "more than" if osh > od + 0.05 else "less than" if osh < od - 0.05 else "about as much as"
        lines.append(f"- {label}: the SH step sends {P(osh)} over the top, {how} the DEM's {P(od)}: "
                     f"**{'within' if abs(osh - od) <= th else 'outside'}** {th} points; near the dam its depth "
                     f"is {'further from' if near > far else 'as close to or closer to'} the DEM's than far from "
                     f"it (L1 {N(near)} against {N(far)}).")
        figure(figs, vf.obstacles, r, 0.84, f"5_obstacles_{tag}", caption=f"{label}: h along y = 0, DEM and SH")
    if not rows:
        return L + ["No paired run finished."]
    L += [table(["case", "L1 near the dam", "L1 far", "retained DEM", "retained SH", "over the top DEM",
                 "over the top SH"], rows), ""] + lines + [""]
    return L + ["How the step's overflow follows the dam's height against the DEM's: section 2. How the SH "
                "deposit in front of the dam depends on the scheme (central-upwind, the default, keeps a dead zone "
                "at rest that drains slowly round the dam's sides; TVD-NOC's creeps at a few cm/s and drains "
                "within seconds) and on the grid: docs/savage-hutter.md, \"The dead zone in front of the dam\".",
                ""] + figs


def cost_rows(c):
    rows = []
    for root, dirs, files in os.walk(c.out):
        if "run_times.toml" not in files or "dem.nc" not in files:
            continue
        r = vm.run(root)
        ws = vm.wall_seconds(root)
        n, steps = vm.safe(vm.particles, r, default=0), vm.safe(vm.dem_steps, r)
        wd = ws.get("dem", math.nan)
        reused = "dem" not in r.times_file  # dem.nc seeded from another run: its time is counted there
        taken = bool(r.times_file.get("dem", {}).get("taken_from"))  # another run's first records (--dem-from)
        shared = bool(r.times_file.get("sh", {}).get("taken_from"))  # sh.nc of a sibling run (paired --sh-from)
        reused = reused or taken
        rows.append((os.path.relpath(root, c.out), n, N(vm.safe(vm.end_time, r)),
                     "taken" if taken else N(wd, 4) + (" (reused)" if reused else ""),
                     "—" if taken else N(n * steps / wd),
                     "shared" if shared else N(ws.get("sh", math.nan), 3), N(ws.get("compare", math.nan), 3),
                     N(ws.get("report", math.nan), 3),
                     math.nan if reused else wd, n * steps, wd))
    return sorted(rows)


def threads_text(r):
    """How many DEM threads a run had, from its stored case (0: all the cores)."""
    try:
        n = int(tomllib.loads(r.ds("dem").getncattr("case")).get("dem", {}).get("threads", 0))
    except (AttributeError, KeyError, ValueError, tomllib.TOMLDecodeError):
        return "its threads unknown"
    cores = os.cpu_count() or 1
    if n == 1:
        return f"one DEM thread; the campaign ran {cores} such runs at once on the {cores} cores"
    return f"{n if n > 0 else cores} DEM threads"


def section6(c):
    L = ["## " + SECTIONS[5], ""]
    rows = cost_rows(c)
    paper_rate = PAPER_PARTICLES * 8.2 / PAPER_STEP / (PAPER_HOURS * 3600)
    L += [table(["run", "particles", "simulated (s)", "DEM wall (s)", "particle-steps/s", "SH wall (s)",
                 "compare (s)", "report (s)"], [r[:8] for r in rows]), "",
          "Wall times from each run's run_times.toml (the last time each part ran; a reused part keeps its "
          "time). DEM wall time includes the settling of the heap. A reused dem.nc (a seeded directory) "
          "lists the time of its first run; \"taken\": the run's DEM is the first records of another run of the "
          "same DEM case to a later end time, the same trajectory (chuteflow paired --dem-from); \"shared\": the "
          "campaign ran this SH case once and the run took its sh.nc, or its first records where it ran further "
          "(chuteflow paired --sh-from).", ""]
    main = [r for r in rows if r[0] == "case1_40P1_h80"]
    if main:
        _, n, _, _, _, _, _, _, _, ps, wd = main[0]
        scaled = wd * PAPER_PARTICLES / max(n, 1) / 3600
        L.append(f"The paper: about {PAPER_HOURS:.0f} h for {PAPER_PARTICLES:,} particles with the rotation "
                 f"constraint on one 3 GHz core, i.e. {paper_rate:.3g} particle-steps/s if it simulated 8.2 s at "
                 f"its {PAPER_STEP} s step. The main case here: {N(wd, 4)} s for {n:,} particles "
                 f"({N(ps / wd)} particle-steps/s), {N(scaled)} h scaled to {PAPER_PARTICLES:,} particles: "
                 f"**{'faster' if scaled < PAPER_HOURS else 'slower'} than the paper by "
                 f"{N(max(scaled, 1e-9) / PAPER_HOURS if scaled > PAPER_HOURS else PAPER_HOURS / max(scaled, 1e-9))}"
                 f" x** (the paper's machine: one core; this run: {threads_text(c.run(main[0][0]))}).")
    total = sum(r[8] for r in rows if math.isfinite(r[8]))
    L += ["", f"Sum of the DEM wall times over the campaign's runs (reused ones counted once): {total / 3600:.2f} h.",
          ""]
    sh_only = sh_only_seconds(c)
    if sh_only:
        L += [f"SH runs of their own (`chuteflow sh`, taken by the paired runs above as \"shared\"): "
              + ", ".join(f"{d} {N(w, 3)} s" for d, w in sh_only) + ".", ""]
    return L


def sh_only_seconds(c):
    """(directory, wall time) of each `chuteflow sh` run of the campaign: an sh.nc alone (no DEM,
    comparison or run_times.toml beside it: a paired run's closure/ has its compare.nc and its time
    in the paired run's), its time from the file (measure.file_wall_seconds)."""
    out = []
    for root, dirs, files in os.walk(c.out):
        if "sh.nc" in files and not {"dem.nc", "compare.nc", "run_times.toml"} & set(files):
            out.append((os.path.relpath(root, c.out), vm.file_wall_seconds(root, "sh")))
    return sorted(out)
