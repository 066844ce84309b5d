#!/usr/bin/python3
"""ctest validate_calibration_choice: the rule that freezes the rolling friction mu_r
(chuteflow_py.validation.campaign.choose_rolling_friction) on hand-made sweeps with known answers,
and the smoke reduction of the sweep files.

    PYTHONPATH=SOURCE_DIR/scripts /usr/bin/python3 tests/validation/check_calibration.py SOURCE_DIR
"""
import os
import sys
import time
import tempfile


def expect(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def check_slots_held(vc, d):
    """campaign.slots_held on manifests as chuteflow sweep rewrites them."""
    m = os.path.join(d, "held", "sweep_runs.toml")
    os.makedirs(os.path.dirname(m), exist_ok=True)
    expect(vc.slots_held(m, 2, 0.0) == 2, "slots_held: no manifest yet, every slot")

    def write(*status):
        with open(m, "w") as f:
            f.write("".join(f'[[run]]\nname = "{k:02d}"\nstatus = "{s}"\n' for k, s in enumerate(status)))
    write("done", "running", "not run")
    expect(vc.slots_held(m, 2, 0.0) == 2, "slots_held: a run not started, every slot")
    write("done", "done", "running")
    expect(vc.slots_held(m, 2, 0.0) == 1, "slots_held: every run started, one running: one slot")
    expect(vc.slots_held(m, 2, time.time() + 60) == 2, "slots_held: a manifest older than the step, every slot")
    write("running", "running")
    expect(vc.slots_held(m, 2, 0.0) == 2, "slots_held: two running, two slots")
    write("done", "done", "done")
    expect(vc.slots_held(m, 2, 0.0) == 1, "slots_held: all done (the summary follows), one slot")


def check_chain(vc, d):
    """campaign.Chain: commands one after another, the first failure ends it, terminate stops it."""
    log = os.path.join(d, "chain.log")
    mark = lambda n: ["/usr/bin/touch", os.path.join(d, n)]  # noqa: E731
    c = vc.Chain([mark("a"), mark("b")], log)
    expect(c.wait() == 0 and os.path.exists(os.path.join(d, "b")), "Chain: both commands, exit 0")
    c = vc.Chain([["/bin/false"], mark("c")], log)
    expect(c.wait() == 1 and not os.path.exists(os.path.join(d, "c")), "Chain: a failure ends it")
    c = vc.Chain([["/bin/sleep", "30"], mark("e")], log)
    expect(c.poll() is None, "Chain: running")
    c.terminate()
    expect(c.wait() != 0 and not os.path.exists(os.path.join(d, "e")), "Chain: terminate stops it, nothing after")
    expect(vc.Chain([], log).poll() == 0, "Chain: nothing to run, done")
    expect(open(log).read().count("$ ") == 4, "Chain: each command started is logged, only those")


def main(src):
    from chuteflow_py.validation import campaign as vc
    choose = vc.choose_rolling_friction
    # 1. a grid point within the paper's ±1.5 points of 17.5 % is taken as it is, the nearest one
    #    (16.8 and 18.6 are both within; 16.8 is 0.7 away, 18.6 is 1.1), whatever the order given.
    g = [(0.3, 18.6, "c"), (0.1, 11.0, "a"), (0.2, 16.8, "b")]
    f = choose(g)
    expect(f["method"] == "grid point" and f["run"] == "b" and f["rolling_friction"] == 0.2, f"grid point: {f}")
    # 2. none within 1.5: mu_r interpolated linearly between the neighbours that bracket 17.5 %:
    #    12 % at 0.1, 22 % at 0.2 -> 0.1 + 5.5 / 10 * 0.1 = 0.155.
    g = [(0.1, 12.0, "a"), (0.2, 22.0, "b"), (0.3, 30.0, "c")]
    f = choose(g)
    expect(f["method"].startswith("interpolated") and abs(f["rolling_friction"] - 0.155) < 1e-12
           and "a (12.00 %)" in f["between"] and "b (22.00 %)" in f["between"], f"interpolation: {f}")
    # Non-monotone: 10 / 25 / 12 % brackets 17.5 twice (0.1-0.2 and 0.2-0.3); the bracket with the
    #    nearer end points (|10-17.5| + |25-17.5| = 15 against 7.5 + 5.5 = 13) is 0.2-0.3:
    #    0.2 + (17.5 - 25) / (12 - 25) * 0.1 = 0.2577 -> 0.258.
    f = choose([(0.1, 10.0, "a"), (0.2, 25.0, "b"), (0.3, 12.0, "c")])
    expect(f["method"].startswith("interpolated") and f["rolling_friction"] == 0.258, f"two brackets: {f}")
    # 3. nothing brackets it: the nearest point, flagged (a sweep all below 17.5).
    f = choose([(0.1, 5.0, "a"), (0.2, 9.0, "b"), (0.3, 12.0, "c")])
    expect("not bracketed" in f["method"] and f["run"] == "c" and f["rolling_friction"] == 0.3, f"not bracketed: {f}")
    # An unfinished point (None, NaN) is not a point; none finished gives no choice.
    f = choose([(0.1, None, "a"), (0.2, float("nan"), "b"), (0.3, 17.0, "c")])
    expect(f["method"] == "grid point" and f["run"] == "c", f"unfinished points skipped: {f}")
    expect(choose([(0.1, None, "a")]) is None, "no finished point gives no choice")
    # The frozen value is what every later case gets, as the one calibrated key.
    expect(vc.frozen_overrides({"rolling_friction": 0.155}) == ["dem.rolling_friction=0.155"], "frozen overrides")
    # frozen.toml round trip: the choice and the sweep read back as written.
    with tempfile.TemporaryDirectory() as d:
        pts = [(0.1, 12.0, "a"), (0.2, 22.0, "b"), (0.3, float("nan"), "c")]
        path = os.path.join(d, "frozen.toml")
        vc.write_frozen(path, choose(pts), pts)
        fz = vc.read_frozen(path)
        expect(fz["rolling_friction"] == 0.155 and fz["grid"]["a"] == [0.1, 12.0] and len(fz["grid"]) == 3,
               f"frozen.toml: {fz}")
    # The smoke reduction keeps two runs of every sweep file and resolves the base path.
    with tempfile.TemporaryDirectory() as d:
        for name in ("calibration_40P1.toml", "dam_height_45P2.toml", "normal_stiffness.toml",
                     "rolling_exponent.toml", "retarding_time.toml"):
            full = os.path.join(src, "cases", "sweeps", name)
            small = vc.reduced_sweep(full, os.path.join(d, name))
            base, runs = vc.sweep_runs(small)
            expect(len(runs) == 2 and os.path.isfile(base), f"{name}: {len(runs)} runs, base {base}")
    base, runs = vc.sweep_runs(os.path.join(src, "cases", "sweeps", "calibration_40P1.toml"))
    expect(len(runs) >= 2 and all(len(r) == 1 and r[0].startswith(vc.CALIBRATED + "=") for r in runs),
           f"calibration sweep: one parameter, {vc.CALIBRATED}: {runs}")
    # The run of a sweep a later step takes its DEM from (the 45 deg closure run: the dams sweep's
    #    80 mm run): values compared as numbers ("0.08" as the manifest writes it), finished runs only.
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "sweep_runs.toml"), "w") as f:
            f.write('[[run]]\nname = "01"\nstatus = "done"\n[run.values]\n"dam.height" = "0.04"\n'
                    '[[run]]\nname = "02"\nstatus = "failed"\n[run.values]\n"dam.height" = "0.08"\n'
                    '[[run]]\nname = "03"\nstatus = "done"\n[run.values]\n"dam.height" = "0.080"\n')
        expect(vc.sweep_run_with(d, {"dam.height": 0.08}) == os.path.join(d, "03"), "sweep_run_with: 0.080 = 0.08")
        expect(vc.sweep_run_with(d, {"dam.height": 0.02}) is None, "sweep_run_with: no such run")
        expect(vc.sweep_run_with(os.path.join(d, "none"), {"dam.height": 0.04}) is None, "sweep_run_with: no sweep")
    closure = [st for st in vc.plan(d, False) if st["name"] == "closure_45P2_h80"]
    expect(len(closure) == 1 and closure[0]["seed"] == "dams_45P2", f"closure step seeded from the dams sweep: {closure}")
    # The order of starting (campaign.startable), on the full plan with two slots and made-up costs.
    steps = vc.plan(d, False)
    names = lambda sts: [st["name"] for st in sts]  # noqa: E731
    cost = {"calibration": 9, "dams_45P2": 5, "dams_45P2_sh": 5, "stiffness": 6, "rolling_exponent": 2,
            "retarding_time": 3}
    every = {st["name"] for st in steps}
    # Nothing done: only the calibration can start, and only with both slots idle.
    expect(names(vc.startable(steps, set(), 2, 2, cost)) == ["calibration"], "the calibration starts first, alone")
    expect(vc.startable(steps, set(), 1, 2, cost) == [], "the calibration waits for every slot")
    expect(vc.slots_of(steps[0], 2) == 2 and vc.slots_of(steps[2], 2) == 1, "the calibration holds every slot")
    # The calibration running with a slot free (its last run started): the dams' SH, which needs no mu_r.
    rest = [st for st in steps if st["name"] != "calibration"]
    expect(names(vc.startable(rest, set(), 1, 2, cost)) == ["dams_45P2_sh"], "the dams' SH beside the calibration")
    # The calibration done: the two costliest ready steps; the dams sweep waits for its SH.
    first = names(vc.startable(rest, {"calibration"}, 2, 2, cost))
    expect(first == ["stiffness", "dams_45P2_sh"], f"costliest first, the dams after their SH: {first}")
    rest = [st for st in rest if st["name"] != "dams_45P2_sh"]
    first = names(vc.startable(rest, {"calibration", "dams_45P2_sh"}, 2, 2, cost))
    expect(first == ["stiffness", "dams_45P2"], f"costliest first: {first}")
    expect(names(vc.startable(rest, {"calibration"}, 1, 2, cost)) == ["stiffness"], "one slot, one step")
    left = [st for st in rest if st["name"] not in ("stiffness", "dams_45P2", "case1_40P1_h80")]
    expect("closure_45P2_h80" not in names(vc.startable(left, {"calibration"}, 2, 2, cost)), "closure needs the dams")
    check_slots_held(vc, d)
    check_chain(vc, d)
    done = every - set(names(left))  # with the dams sweep
    expect(names(vc.startable(left, done, 3, 3, cost)) == ["retarding_time", "rolling_exponent", "closure_45P2_h80"],
           "closure once the dams sweep has finished, last (its DEM is reused)")
    # When a cumulative series (mass over the dam top) reaches 99 % of its final value.
    from chuteflow_py.validation import measure as vm
    expect(vm.settled_by([0.0, 1.0, 2.0, 3.0], [0.0, 5.0, 9.95, 10.0]) == 2.0, "settled_by: 99 % at t = 2")
    expect(vm.settled_by([0.0, 1.0], [0.0, 0.0]) == 0.0, "settled_by: nothing over the top")
    print("OK")


if __name__ == "__main__":
    main(sys.argv[1])
