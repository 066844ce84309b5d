#!/usr/bin/python3
"""ctest validate_paper_smoke: run `scripts/validate-paper --smoke` with the built chuteflow into
a temporary directory and check what it wrote:
- exit 0; OUT/doc/validation.md with the run time at the top and every section heading of
  issue #8 (1-6) plus the summary of disagreements;
- every figure the document references exists and is a PNG; no figure or section failed;
- section 1 calibrates the rolling friction mu_r (its table, the rule, the link to
  docs/retained-mass.md, the friction angles' finding as a sentence); one SH dam treatment: no
  topography run, column or threshold;
- the calibration froze mu_r (dem.rolling_friction) in calibration/frozen.toml and every later
  run's DEM used exactly that value with the EPSD rolling resistance (no per-case tuning);
- docs/validation.md of the source tree was not touched (the smoke writes to its own folder).
- first, SIGTERM to a second smoke campaign stops it as Ctrl-C does: exit 130, no process left.

    /usr/bin/python3 tests/validation/check_smoke.py SOURCE_DIR CHUTEFLOW_EXE
"""
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib

from netCDF4 import Dataset

HEADINGS = ["## 1. 40° P1, 80 mm dam", "## 2. 45° P2, dams of 20, 40 and 80 mm", "## 3. Sensitivities",
            "## 4. Where the depth-integrated model breaks down",
            "## 5. The Savage–Hutter dam: a bed step of its true height",
            "## 6. Cost", "## 7. Rheology or depth-averaging", "## Where this code disagrees with the paper"]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def check_doc(doc_dir):
    path = os.path.join(doc_dir, "validation.md")
    if not os.path.exists(path):
        fail(f"{path} was not written")
    text = open(path, encoding="utf-8").read()
    first = text.splitlines()[:4]
    if not any("Campaign run time:" in line for line in first):
        fail("the run time is not stated at the top")
    pos = [text.find(h) for h in HEADINGS]
    for h, p in zip(HEADINGS, pos):
        if p < 0:
            fail(f"heading missing: {h}")
    if pos != sorted(pos):
        fail("section headings out of order")
    for bad in ("(figure not drawn", "(this section stopped", "Traceback"):
        if bad in text:
            line = next(x for x in text.splitlines() if bad in x)
            fail(f"the smoke document has a failure: {line}")
    sec1 = text[pos[0]:pos[1]]
    for must in ("### Calibration of the rolling friction mu_r", "| run | mu_r | DEM retained | SH retained |",
                 "`choose_rolling_friction`", "docs/retained-mass.md", "5.9–6.8 %", "1_calibration.png"):
        if must not in sec1:
            fail(f"section 1 lacks {must!r}")
    if "**mu_r = " not in text[:pos[0]]:
        fail("the header does not state the frozen mu_r")
    for gone in ("SH topography", "SH (topography)", "topography treatment", "obstacle treatments are equally"):
        if gone in text:
            fail(f"the document still compares a second SH obstacle treatment: {gone!r}")
    figs = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    if len(figs) < 20:
        fail(f"only {len(figs)} figures referenced")
    for f in figs:
        p = os.path.join(doc_dir, f)
        if not os.path.isfile(p):
            fail(f"referenced figure missing: {f}")
        with open(p, "rb") as fh:
            if fh.read(8) != b"\x89PNG\r\n\x1a\n":
                fail(f"not a PNG: {f}")
    return len(figs)


def check_frozen(out):
    with open(os.path.join(out, "calibration", "frozen.toml"), "rb") as f:
        fz = tomllib.load(f)
    if not (isinstance(fz.get("rolling_friction"), float) and fz.get("method")):
        fail(f"calibration/frozen.toml has no rolling_friction and method: {fz}")
    checked = 0
    for root, _, files in os.walk(out):
        if "topography" in root:
            fail(f"{root}: a topography run (the SH treatments are one; the plan runs each case once)")
        if "dem.nc" not in files or os.path.basename(os.path.dirname(root)) == "calibration":
            continue
        with Dataset(os.path.join(root, "dem.nc")) as d:
            dem = tomllib.loads(d.getncattr("case"))["dem"]
        if dem.get("rolling_resistance") != "epsd" or abs(dem.get("rolling_friction", -1.0) -
                                                          fz["rolling_friction"]) > 1e-12:
            fail(f"{root}: dem.rolling_resistance = {dem.get('rolling_resistance')}, rolling_friction = "
                 f"{dem.get('rolling_friction')}, frozen epsd with {fz['rolling_friction']}")
        checked += 1
    if checked < 9:  # the main case, 2 dams, 2 x 3 sensitivities
        fail(f"only {checked} runs after the calibration")
    return checked


def processes_naming(text):
    """Pids of the processes whose command line contains `text`."""
    out = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                if text.encode() in f.read():
                    out.append(int(pid))
        except OSError:
            pass
    return out


def check_stop(src, exe):
    """SIGTERM to the script alone (as `kill` of a campaign run in the background, where SIGINT
    is ignored) stops it as Ctrl-C does: its running step is stopped and waited for, exit 130,
    no chuteflow process of the campaign left behind."""
    out = tempfile.mkdtemp(prefix="chuteflow_validate_stop_")
    try:
        with open(os.path.join(out, "script.log"), "w") as log:
            p = subprocess.Popen(["/usr/bin/python3", os.path.join(src, "scripts", "validate-paper"), "--smoke",
                                  "--out", out, "--exe", exe], stdout=log, stderr=subprocess.STDOUT)
        # The calibration sweep has started a paired run: a run directory with its log.
        cal = os.path.join(out, "calibration")
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and p.poll() is None:
            if os.path.isdir(cal) and any(os.path.exists(os.path.join(cal, e, "paired.log")) for e in os.listdir(cal)):
                break
            time.sleep(0.1)
        if p.poll() is not None:
            fail(f"the campaign ended (exit {p.returncode}) before it could be stopped")
        p.send_signal(signal.SIGTERM)
        try:
            rc = p.wait(timeout=60)  # the solvers stop at their next step, well under a second here
        except subprocess.TimeoutExpired:
            p.kill()
            fail("validate-paper did not stop within 60 s of SIGTERM")
        text = open(os.path.join(out, "script.log")).read()
        if rc != 130 or "interrupted" not in text:
            fail(f"validate-paper stopped by SIGTERM exited {rc} (130 asked):\n{text[-2000:]}")
        left = processes_naming(out)
        if left:
            for pid in left:
                os.kill(pid, signal.SIGKILL)
            fail(f"processes of the stopped campaign left running: {left}")
    finally:
        shutil.rmtree(out, ignore_errors=True)


def main(src, exe):
    check_stop(src, exe)
    target = os.path.join(src, "docs", "validation.md")
    before = os.stat(target).st_mtime_ns if os.path.exists(target) else None
    out = tempfile.mkdtemp(prefix="chuteflow_validate_")
    try:
        p = subprocess.run(["/usr/bin/python3", os.path.join(src, "scripts", "validate-paper"), "--smoke",
                            "--out", out, "--exe", exe], capture_output=True, text=True)
        print(p.stdout[-4000:], p.stderr[-4000:])
        if p.returncode != 0:
            fail(f"validate-paper --smoke exited {p.returncode}")
        n = check_doc(os.path.join(out, "doc"))
        runs = check_frozen(out)
        after = os.stat(target).st_mtime_ns if os.path.exists(target) else None
        if after != before:
            fail("the smoke run wrote docs/validation.md of the source tree")
        print(f"OK: {n} figures, {runs} runs with the frozen mu_r")
    finally:
        shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
