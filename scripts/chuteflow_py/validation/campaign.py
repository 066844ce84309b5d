"""The validation campaign of scripts/validate-paper (issue #8): what is run, with which case
keys, in which directory, and the calibration that freezes the rolling friction mu_r
(`dem.rolling_friction`, the EPSD static rolling resistance; docs/retained-mass.md).

Every step is a `chuteflow sweep` or `chuteflow paired` run, or the `chuteflow sh` runs of a
sweep's SH cases ahead of it; they reuse finished outputs by the resolved case stored in them, so
running the campaign again redoes only what is missing.
"""
import math
import os
import re
import shutil
import subprocess
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))  # scripts/chuteflow_py/validation/
CASES = os.path.join(ROOT, "cases")
TARGET_RETAINED = 17.5  # % of the released mass held back by the 80 mm dam at P1, 40 deg (paper §7)
PAPER_DEM_ACCURACY = 1.5  # points: the paper's DEM came within ±1.5 % of the experiment
ACCEPT = 3.0  # points: the acceptance for our DEM

# End times. Main case: the paper's last snapshot, Fig. 8e at 8.2 s, shows the final deposit,
# and the 17.5 % is the mass in it; the calibration uses the same 8.2 s so that its chosen run
# *is* the main case. The 45 deg dams (Fig. 9 shows deposits without a time): 4.0 s — the front
# stops by about 1.2 s (40 deg P1; docs/validation.md shows it) and the overflow over the top is
# over when it does; only the slow creep of the dead zone goes on. Sensitivities: 3.0 s, the
# time of the paper's sensitivity snapshots (Fig. 7). `scripts/validate-paper --dry-run` prints
# the DEM work of the plan; docs/validation.md checks for every run whether the DEM is at rest at
# its end and says so where it is not.
FULL = {"end_main": 8.2, "end_dams": 4.0, "end_sens": 3.0, "common": []}
# Smoke (CI): 200 particles, 0.3 s, short settling, a coarse SH grid, two points per sweep.
SMOKE = {"end_main": 0.3, "end_dams": 0.3, "end_sens": 0.3,
         "common": ["release.particles=200", "dem.settle_max_time=0.2", "dem.grow_time=0.02",
                    "sh.cells_s=64", "sh.cells_y=33", "compare.wet_depth=0.0002"]}


def stations(dam_position, thickness=0.01):
    """compare.stations: far upstream (0.2 m), the defaults (0.15 m, 0.01 m upstream, 0.05 m
    behind the dam) and 0.2 m onto the run-out (1.28 m at both angles to within 3 mm)."""
    p = dam_position
    return "compare.stations=[{:.3f}, {:.3f}, {:.3f}, {:.3f}, 1.280]".format(p - 0.2, p - 0.15, p - 0.01,
                                                                             p + thickness + 0.05)


P1, P2 = 0.65, 0.81


def plan(out, smoke):
    """The steps in the order of the document. Each: name, kind (sweep/paired, or sh: the SH of
    each run of a sweep file, sh_argvs), source file, dir, overrides, `seed` (where finished DEM
    outputs may be taken from), `sh_from` (a step whose finished SH its runs may take, or its
    first records when it ran further), `after` (steps that must have finished first),
    `dem_from` (the calibration, whose chosen run's DEM the runs of that DEM case take to their
    end time), `closure` (paired --closure) and `alone` (runs with every slot; scripts/validate-paper
    starts the others as their needs finish, two at once on two cores: campaign.startable)."""
    mode = SMOKE if smoke else FULL
    c = mode["common"]
    main = [f"output.end_time={mode['end_main']}"] + c
    dams = [f"output.end_time={mode['end_dams']}"] + c
    sens = [f"output.end_time={mode['end_sens']}"] + c
    sw = lambda n: os.path.join(CASES, "sweeps", n)  # noqa: E731
    # One SH obstacle treatment: the dam is a bed step of its height in both schemes, and
    # sh.obstacle = "topography" names the same treatment (docs/savage-hutter.md), so the
    # campaign runs each case once, with the default.
    return [
        # Every other step but the dams' SH waits for the calibration's mu_r: it starts alone, with
        # every slot, and frees them as its last runs start (slots_held).
        dict(name="calibration", kind="sweep", src=sw("calibration_40P1.toml"), frozen=False, alone=True,
             set=main + [stations(P1)]),
        dict(name="case1_40P1_h80", kind="paired", src=os.path.join(CASES, "chiou40_P1_h80.toml"), frozen=True,
             set=main + [stations(P1)], seed="calibration", closure=not smoke),
        # The dams' SH need no mu_r: they run as soon as a slot is free, which is while the
        # calibration's last run has a core to itself (slots_held), and the dams sweep takes them.
        dict(name="dams_45P2_sh", kind="sh", src=sw("dam_height_45P2.toml"), frozen=False, set=dams + [stations(P2)]),
        dict(name="dams_45P2", kind="sweep", src=sw("dam_height_45P2.toml"), frozen=True, set=dams + [stations(P2)],
             sh_from="dams_45P2_sh", after=["dams_45P2_sh"]),
        # The closure fitted to the DEM at 45 degrees (docs/closure.md); the smoke runs are too small to fit.
        # Its DEM is the dams sweep's 80 mm run (the same case), reused through the seed.
        *([dict(name="closure_45P2_h80", kind="paired", src=os.path.join(CASES, "chiou45_P2_h80.toml"), frozen=True,
                set=dams + [stations(P2)], closure=True, seed="dams_45P2", seed_values={"dam.height": 0.08})]
          if not smoke else []),
        # Its k_n = 1200 N/m run is the main case to 3 s: it takes the first records of the
        # calibration's chosen run (chuteflow sweep --dem-from; `dem_from`). Its SH case is the
        # calibration's to 3 s: its runs take the first records of that SH (`sh_from`).
        dict(name="stiffness", kind="sweep", src=sw("normal_stiffness.toml"), frozen=True, set=sens + [stations(P1)],
             dem_from="calibration", sh_from="calibration"),
        # The n and lambda sweeps change [dem] keys only: their SH is the stiffness sweep's, taken
        # from there when it has finished (chuteflow sweep --sh-from; `sh_from`).
        dict(name="rolling_exponent", kind="sweep", src=sw("rolling_exponent.toml"), frozen=True,
             set=sens + [stations(P1)], sh_from="stiffness"),
        dict(name="retarding_time", kind="sweep", src=sw("retarding_time.toml"), frozen=True,
             set=sens + [stations(P1)], sh_from="stiffness"),
    ]


def toml_value(v):
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(v)


def reduced_sweep(src, dest):
    """A copy of a sweep file with its base made absolute and each list cut to its first and
    last value (the last parameter) or its first (the others): two runs per sweep (smoke)."""
    with open(src, "rb") as f:
        sw = tomllib.load(f)
    base = os.path.normpath(os.path.join(os.path.dirname(src), sw["base"]))
    params = list(sw["sweep"]["parameters"].items())
    lines = [f"# reduced from {src} by scripts/validate-paper --smoke", f"base = {toml_value(base)}", "",
             "[sweep]", f"mode = {toml_value(sw['sweep'].get('mode', 'product'))}", "", "[sweep.parameters]"]
    for i, (k, vals) in enumerate(params):
        keep = [vals[0], vals[-1]] if i == len(params) - 1 and len(vals) > 1 else [vals[0]]
        lines.append(f"{toml_value(k)} = {toml_value(keep)}")
    if "set" in sw:
        lines += ["", "[set]"] + [f"{toml_value(k)} = {toml_value(v)}" for k, v in sw["set"].items()]
    os.makedirs(os.path.dirname(dest), exist_ok=True)
    with open(dest, "w") as f:
        f.write("\n".join(lines) + "\n")
    return dest


def sweep_runs(src):
    """The base case and the overrides of each run of a sweep file (product or zip)."""
    with open(src, "rb") as f:
        sw = tomllib.load(f)
    params = list(sw["sweep"]["parameters"].items())
    fixed = [f"{k}={toml_value(v)}" for k, v in sw.get("set", {}).items()]
    combos = [[]]
    if sw["sweep"].get("mode", "product") == "zip":
        combos = [[(k, v[i]) for k, v in params] for i in range(len(params[0][1]))]
    else:
        for k, vals in params:
            combos = [c + [(k, v)] for c in combos for v in vals]
    base = os.path.normpath(os.path.join(os.path.dirname(src), sw["base"]))
    return base, [fixed + [f"{k}={toml_value(v)}" for k, v in combo] for combo in combos]


def sweep_run_with(sweep_dir, values):
    """The directory of the finished run of a sweep whose values include `values` (numbers
    compared as numbers), or None."""
    def same(a, b):
        try:
            return float(a) == float(b)
        except (TypeError, ValueError):
            return a == b
    for name, vals, status in sweep_run_dirs(sweep_dir):
        if status == "done" and all(k in vals and same(vals[k], v) for k, v in values.items()):
            return os.path.join(sweep_dir, name)
    return None


def sweep_run_dirs(sweep_dir):
    """(name, values) of the runs a finished sweep lists in sweep_runs.toml."""
    path = os.path.join(sweep_dir, "sweep_runs.toml")
    if not os.path.exists(path):
        return []
    with open(path, "rb") as f:
        m = tomllib.load(f)
    return [(r["name"], r.get("values", {}), r.get("status", "")) for r in m.get("run", [])]


# --- calibration ---------------------------------------------------------------------------

CALIBRATED = "dem.rolling_friction"  # the one calibrated key (cases/sweeps/calibration_40P1.toml)


def frozen_overrides(frozen):
    return [f"{CALIBRATED}={frozen['rolling_friction']}"]


def choose_rolling_friction(points):
    """points: [(mu_r, retained %, run)]. The frozen mu_r, and how it was chosen:
    1. the grid point nearest 17.5 % if within the paper's ±1.5 points;
    2. else mu_r interpolated linearly between the two neighbouring grid points whose retained
       masses bracket 17.5 % (the bracket with the nearest end points), rounded to 0.001;
    3. else the nearest grid point, and the document says the grid does not reach the target."""
    pts = sorted((p for p in points if p[1] is not None and math.isfinite(p[1])), key=lambda p: p[0])
    if not pts:
        return None
    best = min(pts, key=lambda p: abs(p[1] - TARGET_RETAINED))
    if abs(best[1] - TARGET_RETAINED) <= PAPER_DEM_ACCURACY:
        return dict(rolling_friction=best[0], method="grid point", run=best[2], retained_percent=best[1])
    brackets = [(abs(a[1] - TARGET_RETAINED) + abs(b[1] - TARGET_RETAINED), a, b) for a, b in zip(pts, pts[1:])
                if (a[1] - TARGET_RETAINED) * (b[1] - TARGET_RETAINED) < 0]
    if brackets:
        _, a, b = min(brackets, key=lambda x: x[0])
        mu = a[0] + (TARGET_RETAINED - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
        return dict(rolling_friction=round(mu, 3), method="interpolated in mu_r", run="",
                    retained_percent=float("nan"), between=f"{a[2]} ({a[1]:.2f} %) and {b[2]} ({b[1]:.2f} %)")
    return dict(rolling_friction=best[0], method="nearest grid point (target not bracketed)", run=best[2],
                retained_percent=best[1])


def write_frozen(path, frozen, points):
    lines = ["# Frozen by scripts/validate-paper from the calibration sweep; every later case of the",
             f"# campaign reads rolling_friction (as {CALIBRATED}). Delete this file to calibrate again.",
             *(f"{k} = {toml_value(v if not (isinstance(v, float) and math.isnan(v)) else 'nan')}"
               for k, v in frozen.items()),
             f"target_retained_percent = {TARGET_RETAINED}", "", "[grid]  # run = [mu_r, DEM retained %]"]
    for mu, r, run in points:
        lines.append(f"{toml_value(run)} = [{mu}, {r if r is not None and math.isfinite(r) else 'nan'}]")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, path)


def read_frozen(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


# --- running -------------------------------------------------------------------------------

# A run's outputs another run of the same case reuses, in the order chuteflow paired makes them.
RUN_OUTPUTS = ("settled.nc", "dem.nc", "sh.nc", "compare.nc")


def link_outputs(src_dir, dest_dir, names=("settled.nc", "dem.nc")):
    """Hard-link (or copy) finished outputs into a run directory that lacks them; chuteflow
    reuses them only if the case stored in them matches, so a wrong seed costs nothing."""
    os.makedirs(dest_dir, exist_ok=True)
    with open(os.path.join(dest_dir, "seeded_from.txt"), "w") as f:
        # Relative, so that the campaign's directory can be moved; the cost table takes reused
        # parts' wall times from there (measure.wall_seconds).
        f.write(os.path.relpath(os.path.abspath(src_dir), os.path.abspath(dest_dir)) + "\n")
    for n in names:
        s, d = os.path.join(src_dir, n), os.path.join(dest_dir, n)
        if os.path.exists(s) and not os.path.exists(d):
            try:
                os.link(s, d)
            except OSError:
                shutil.copy2(s, d)


def sh_sources(out, step):
    """The run directories of the step `step` names in `sh_from` that hold an sh.nc; chuteflow
    sweep --sh-from (once for each) gives each run the first that holds its SH case, finished."""
    d = os.path.join(out, step.get("sh_from") or "")
    if not step.get("sh_from") or not os.path.isdir(d):
        return []
    return [os.path.join(d, e) for e in sorted(os.listdir(d)) if os.path.isfile(os.path.join(d, e, "sh.nc"))]


def sh_run_dir(overrides, k):
    """The directory name of a sweep run's SH ahead of it: its number and swept values."""
    return f"{k + 1:02d}_" + "_".join(overrides) if overrides else f"{k + 1:02d}"


def sh_argvs(exe, step, sweep_file, out_dir):
    """`chuteflow sh` of each run of a kind "sh" step's sweep file, into out_dir/<sh_run_dir>,
    one thread each; a run whose sh.nc is complete is left out (sweep --sh-from checks its case)."""
    from netCDF4 import Dataset
    base, runs = sweep_runs(sweep_file)
    argvs = []
    for k, ov in enumerate(runs):
        d = os.path.join(out_dir, sh_run_dir(ov, k))
        try:
            with Dataset(os.path.join(d, "sh.nc")) as ds:
                if ds.getncattr("status") == "complete":
                    continue
        except (OSError, AttributeError):
            pass
        argv = [exe, "sh", base, "--out", d, "-q"]
        for o in step["set"] + ov + ["sh.threads=1"]:
            argv += ["--set", o]
        argvs.append(argv)
    return argvs


def dem_source(out, step, frozen):
    """The calibration's chosen run directory for a step with `dem_from`, or None (no step
    else, or mu_r interpolated between grid points: no run has it); chuteflow sweep --dem-from
    takes its DEM only for runs of the same DEM case."""
    if step.get("dem_from") != "calibration" or not frozen or not frozen.get("run"):
        return None
    d = os.path.join(out, "calibration", frozen["run"])
    return d if os.path.isfile(os.path.join(d, "dem.nc")) else None


def needs(step):
    """The steps that must have finished before `step` starts: the calibration for a step with
    the frozen mu_r, the step it takes its DEM from, and those it names in `after`."""
    return (({"calibration"} if step["frozen"] else set()) | ({step["seed"]} if step.get("seed") else set())
            | set(step.get("after", ())))


def slots_of(step, total):
    """Slots (DEM runs at once) a step is given: all of them for a step marked `alone` (the
    calibration, which every other step waits for), else one (one DEM run at a time)."""
    return total if step.get("alone") else 1


def slots_held(manifest, slots, since):
    """The slots a running sweep step given `slots` still holds: all of them until its manifest
    (DIR/sweep_runs.toml, which chuteflow sweep rewrites as its runs start and end) shows every
    run started, then one per run still running, at least one (the sweep's summary follows its
    last run). A manifest older than `since` (the step's start, time.time()) is a previous
    invocation's: all."""
    try:
        if os.path.getmtime(manifest) < since:
            return slots
        with open(manifest, "rb") as f:
            status = [r.get("status", "") for r in tomllib.load(f).get("run", [])]
    except (OSError, tomllib.TOMLDecodeError):
        return slots
    if not status or "not run" in status:
        return slots
    return max(1, min(slots, status.count("running")))


def startable(pending, finished, free, total, cost):
    """The pending steps to start now, in order, with `free` of `total` slots idle: those whose
    needs have finished, the costliest first (`cost`: name -> DEM particle-steps), each in one
    slot; a ready step marked `alone` only when every slot is idle, and nothing beside it at its
    start (later in the slots it frees, slots_held)."""
    ready = sorted((st for st in pending if needs(st) <= finished), key=lambda st: -cost.get(st["name"], 0))
    alone = [st for st in ready if st.get("alone")]
    if alone:
        return alone[:1] if free == total else []
    return ready[:max(free, 0)]


class Chain:
    """Commands run one after another, each's output appended to one log, the first that fails
    ending the chain; polled like a subprocess.Popen (poll, terminate, wait, returncode)."""

    def __init__(self, argvs, log_path):
        self.argvs, self.log_path, self.p = list(argvs), log_path, None
        self.returncode = None if self.argvs else 0
        if self.argvs:
            self._start()

    def _start(self):
        with open(self.log_path, "a") as log:
            log.write("$ " + " ".join(self.argvs[0]) + "\n")
            log.flush()
            self.p = subprocess.Popen(self.argvs.pop(0), stdout=log, stderr=subprocess.STDOUT)

    def poll(self):
        while self.returncode is None:
            rc = self.p.poll()
            if rc is None:
                return None
            if rc != 0 or not self.argvs:
                self.returncode = rc
            else:
                self._start()
        return self.returncode

    def terminate(self):
        self.argvs = []  # none after the one running
        if self.returncode is None:
            self.p.terminate()

    def wait(self):
        while self.poll() is None:
            self.p.wait()
        return self.returncode


def start_command(argvs, log_path):
    """Start the commands argvs one after another, their output appended to log_path; (Chain,
    start time)."""
    os.makedirs(os.path.dirname(log_path), exist_ok=True)
    return Chain(argvs, log_path), time.monotonic()


def check_info(exe, case, overrides):
    """Particles and DEM steps of one case, from `chuteflow check`."""
    argv = [exe, "check", case] + sum((["--set", o] for o in overrides), [])
    out = subprocess.run(argv, capture_output=True, text=True).stdout
    p = re.search(r"particles\s+(\d+)", out)
    s = re.search(r"steps\s+(\d+) to t", out)
    dt = re.search(r"time step\s+([0-9.e+-]+) s", out)
    return (int(p.group(1)) if p else 0, int(s.group(1)) if s else 0, float(dt.group(1)) if dt else float("nan"))


def dem_runs(step, frozen, sweep_file):
    """(case file, overrides) of each DEM the step needs."""
    fz = frozen_overrides(frozen) if (step["frozen"] and frozen) else []
    if step["kind"] == "sh":
        return []
    if step["kind"] == "paired":
        return [(step["src"], step["set"] + fz)]
    base, runs = sweep_runs(sweep_file)
    return [(base, ov + step["set"] + fz) for ov in runs]


def estimate(exe, steps, sweep_files, frozen, echo, settle_time=0.23):
    """Print the campaign's DEM particle-steps: flow to end_time plus settling (0.23 s simulated,
    measured for the filled cap; docs/dem.md). Returns the total and each step's (none for a
    step whose DEM is reused), the order in which steps are started."""
    total, cost = 0, {}
    for st in steps:
        if st["kind"] == "sh":
            ahead = [o["name"] for o in steps if st["name"] in o.get("after", ())]
            echo(f"  {st['name']:28s} no DEM: the SH of each run of {', '.join(ahead) or 'its sweep'}, ahead of it")
            continue
        runs = dem_runs(st, frozen or {"rolling_friction": 0.2},
                        sweep_files.get(st["name"], st["src"]))
        sub = 0
        for case, ov in runs:
            n, steps_n, dt = check_info(exe, case, ov)
            settle = settle_time / dt if math.isfinite(dt) and dt > 0 else 0
            sub += n * (steps_n + settle)
        sub_note = ""
        if st["name"] == "case1_40P1_h80":
            sub_note = " (none if the calibration's chosen run is reused)"
        elif st.get("seed_values"):  # always the run of the sweep it names
            sub_note = f" (none: {st['seed']}'s run is reused, not counted)"
        elif st.get("dem_from"):
            sub_note = f" (a run of the {st['dem_from']}'s chosen DEM case takes that DEM: counted here)"
        echo(f"  {st['name']:28s} {len(runs):2d} DEM runs, {sub:.3g} particle-steps{sub_note}")
        if not st.get("seed_values"):
            total += sub
        cost[st["name"]] = 0 if st.get("seed") else sub
    for st in steps:  # a step ahead of others is started as early as the costliest of them
        if st["kind"] == "sh":
            cost[st["name"]] = max([cost.get(o["name"], 0) for o in steps if st["name"] in o.get("after", ())] + [0])
    return total, cost


def add_campaign_time(out, seconds):
    """Accumulate the wall time of every invocation in OUT/campaign_time.toml (a resumed
    campaign adds its part), read by the document's first line."""
    path = os.path.join(out, "campaign_time.toml")
    prev = {}
    if os.path.exists(path):
        with open(path, "rb") as f:
            prev = tomllib.load(f)
    total = float(prev.get("wall_seconds", 0.0)) + seconds
    n = int(prev.get("invocations", 0)) + 1
    stamp = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    with open(path + ".tmp", "w") as f:
        f.write(f"# Wall time of scripts/validate-paper in {out}, summed over its invocations.\n"
                f"wall_seconds = {total}\ninvocations = {n}\nlast_seconds = {seconds}\nfinished = \"{stamp}\"\n")
    os.replace(path + ".tmp", path)
