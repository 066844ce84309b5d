#!/usr/bin/python3
"""CTest report_chromium_e2e: the report as a reader sees it, in headless Chromium.

Two pages: the default case's short paired run (RUN_DIR: `chuteflow paired` with the default
case, 200 particles, end time 0.3 s; a finished run there is reused, as paired reuses its
outputs) and the synthetic files of make_fixture.py (every variable present, the dam force of
both models included). On each, after load, in the browser: the text has no "nan", "inf" or
"None"; every table has a data row; every image decoded (naturalWidth > 0) and is not blank
(its pixels, drawn to a canvas, take more than one value); the section headings are the eleven
sections in order; the fixture's section 10 (the closure) has its table of both SH runs. A screenshot of the first screen of each page goes next to RUN_DIR.

usage: e2e_report.py CHUTEFLOW_EXE CHROMIUM_EXE RUN_DIR
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SECTIONS = ["1. The case", "2. Particles and depth", "3. Froude number", "4. Discrepancy and breakdown",
            "5. Centre-line profiles", "6. Velocity over depth", "7. Time series", "8. Deposits",
            "9. Impact on the dam", "10. Rheology or depth-averaging?", "11. Metrics"]
# The default case, short: 200 particles settle in about a minute; 0.3 s of flow reaches the dam.
SHORT_RUN = ["--set", "output.end_time=0.3", "--set", "release.particles=200"]
BAD_WORDS = re.compile(r"\b(nan|NaN|inf|Inf|None)\b")
# Runs after load; writes its findings as JSON into <pre id=probe>, which --dump-dom prints.
PROBE = """<script>window.addEventListener('load', function () {
  var r = {images: 0, broken: [], blank: [], tainted: 0, empty_tables: [], headings: []};
  document.querySelectorAll('img').forEach(function (im, k) {
    r.images++;
    if (!(im.complete && im.naturalWidth > 0)) { r.broken.push(im.alt || k); return; }
    var c = document.createElement('canvas'); c.width = im.naturalWidth; c.height = im.naturalHeight;
    var g = c.getContext('2d'); g.drawImage(im, 0, 0);
    try {
      var d = g.getImageData(0, 0, c.width, c.height).data, first = d[0] + ',' + d[1] + ',' + d[2], same = true;
      for (var i = 0; i < d.length && same; i += 4 * 97) same = (d[i] + ',' + d[i + 1] + ',' + d[i + 2]) === first;
      if (same) r.blank.push(im.alt || k);
    } catch (e) { r.tainted++; }
  });
  document.querySelectorAll('table').forEach(function (t, k) {
    var rows = Array.from(t.querySelectorAll('tr')).filter(function (tr) { return tr.querySelector('td'); });
    if (rows.length === 0) r.empty_tables.push(k + ': ' + t.innerText.slice(0, 80));
  });
  r.headings = Array.from(document.querySelectorAll('h2')).map(function (e) { return e.textContent; });
  var text = document.body.innerText;
  var p = document.createElement('pre'); p.id = 'probe';
  p.textContent = 'PROBE' + JSON.stringify(r) + 'END';
  document.body.appendChild(p);
  var q = document.createElement('pre'); q.id = 'text'; q.textContent = 'TEXT' + text + 'ENDTEXT';
  document.body.appendChild(q);
});</script>"""


def chromium_args(chromium, profile):
    return [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--disable-dev-shm-usage", "--hide-scrollbars", f"--user-data-dir={profile}",
            "--virtual-time-budget=20000"]


def check_page(report, chromium, work, shot):
    """The failures of one report.html (an empty list when it passes)."""
    with open(report, encoding="utf-8") as f:
        page = f.read()
    probe_page = os.path.join(work, "probe.html")
    with open(probe_page, "w", encoding="utf-8") as f:
        f.write(page.replace("</body>", PROBE + "</body>"))
    profile = os.path.join(work, "profile")
    os.makedirs(profile, exist_ok=True)
    out = subprocess.run(chromium_args(chromium, profile) + ["--dump-dom", "file://" + probe_page],
                         capture_output=True, text=True, timeout=170)
    m = re.search(r"PROBE(\{.*?\})END", out.stdout, re.S)
    t = re.search(r"TEXT(.*?)ENDTEXT", out.stdout, re.S)
    if not m or not t:
        return [f"no probe output from chromium: {out.stdout[-1500:]} {out.stderr[-3000:]}"]
    r = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&").replace("&lt;", "<").replace("&gt;", ">"))
    text = t.group(1)
    fails = []
    bad = sorted({w.group(0) + ": ..." + text[max(0, w.start() - 60):w.end() + 20].replace("\n", " ")
                  for w in BAD_WORDS.finditer(text)})
    if bad:
        fails.append(f"the text shows {len(bad)} nan/inf/None: " + " | ".join(bad[:8]))
    if r["images"] < 10 or r["broken"] or r["blank"] or r["tainted"]:
        fails.append(f"images: {r['images']}, broken {r['broken']}, blank {r['blank']}, unreadable {r['tainted']}")
    if r["empty_tables"]:
        fails.append(f"tables without a data row: {r['empty_tables']}")
    if r["headings"] != SECTIONS:
        fails.append(f"sections {r['headings']}, expected {SECTIONS}")
    print(f"{report}: {r['images']} images decoded and not blank, {len(r['headings'])} sections in order, "
          f"no table without a data row" if not fails else f"{report}: FAIL")
    subprocess.run(chromium_args(chromium, profile) + ["--window-size=1280,2400", f"--screenshot={shot}",
                                                       "file://" + report], capture_output=True, timeout=170)
    return fails


def main():
    exe, chromium, run = sys.argv[1], sys.argv[2], os.path.abspath(sys.argv[3])
    if not chromium or not os.path.exists(chromium):
        print(f"chromium not found ({chromium})")
        return 1
    p = subprocess.run([exe, "paired", "-q", "--out", run] + SHORT_RUN, capture_output=True, text=True)
    if p.returncode != 0:
        print(f"chuteflow paired exited {p.returncode}:\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
        return 1
    work = tempfile.mkdtemp(prefix="chuteflow_e2e_")
    try:
        fixture = os.path.join(work, "fixture")
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "make_fixture.py"), fixture], check=True)
        subprocess.run([exe, "report", "-q", fixture], check=True)
        fails = []
        for report, shot in ((os.path.join(run, "report.html"), run + "_report.png"),
                             (os.path.join(fixture, "report.html"), run + "_fixture.png")):
            fails += [f"{report}: {f}" for f in check_page(report, chromium, work, shot)]
        with open(os.path.join(fixture, "report.html"), encoding="utf-8") as f:
            page = f.read()
        for want in ("SH, fitted closure", "What the closure does not remove", "closure_mu_h", "closure_mu_fr"):
            if want not in page:
                fails.append(f"{fixture}/report.html: section 10 lacks {want!r}")
        for f in fails:
            print("FAIL", f)
        return 1 if fails else 0
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
