#!/usr/bin/python3
"""End-to-end: a small report (synthetic netCDF files, tests/app/make_fixture.py) rendered in
headless Chromium; every <img> must have loaded (naturalWidth > 0) and the page must have the
nine section headings. usage: e2e_report.py CHUTEFLOW_EXE CHROMIUM_EXE"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SECTIONS = ["1. The case", "2. Particles and depth", "3. Froude number", "4. Discrepancy and breakdown",
            "5. Centre-line profiles", "6. Velocity over depth", "7. Time series", "8. Deposits", "9. Metrics"]
# Runs after load: marks every image and counts the headings in the DOM that --dump-dom prints.
PROBE = """<script>window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img'), bad = 0;
  imgs.forEach(function (i) { if (!(i.complete && i.naturalWidth > 0)) bad++; });
  var h = Array.from(document.querySelectorAll('h2')).map(function (e) { return e.textContent; });
  var p = document.createElement('pre'); p.id = 'probe';
  p.textContent = 'images=' + imgs.length + ' broken=' + bad + ' headings=' + JSON.stringify(h);
  document.body.appendChild(p);
});</script>"""


def main():
    exe, chromium = sys.argv[1], sys.argv[2] if len(sys.argv) > 2 else "/usr/bin/chromium"
    if not chromium or not os.path.exists(chromium):
        print(f"chromium not found ({chromium})")
        return 1
    work = tempfile.mkdtemp(prefix="chuteflow_e2e_")
    try:
        run = os.path.join(work, "run")
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "make_fixture.py"), run], check=True)
        subprocess.run([exe, "report", "-q", run], check=True)
        with open(os.path.join(run, "report.html"), encoding="utf-8") as f:
            page = f.read()
        probe_page = os.path.join(work, "probe.html")
        with open(probe_page, "w", encoding="utf-8") as f:
            f.write(page.replace("</body>", PROBE + "</body>"))
        profile = os.path.join(work, "profile")
        os.makedirs(profile)
        cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               "--disable-dev-shm-usage", f"--user-data-dir={profile}", "--virtual-time-budget=10000",
               "--dump-dom", "file://" + probe_page]
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=150)
        m = re.search(r"images=(\d+) broken=(\d+) headings=(\[.*?\])", out.stdout)
        if not m:
            print("no probe output from chromium:\n", out.stdout[-2000:], out.stderr[-4000:])
            return 1
        images, broken, headings = int(m.group(1)), int(m.group(2)), m.group(3)
        print(f"chromium: {images} images, {broken} broken; headings {headings}")
        ok = images >= 10 and broken == 0 and all(s in headings for s in SECTIONS)
        return 0 if ok else 1
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
