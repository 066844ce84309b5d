"""What docs/validation.md's two writers share (doc.py: sections 1-2 and the page;
doc_sections.py: sections 3-6): the section titles, the verdict thresholds, number formats and
the markdown table and figure helpers."""
from ..rundata import Missing
from . import measure as vm

SECTIONS = ["1. 40° P1, 80 mm dam: calibration, retained mass, front, Figs. 8, 10, 11a",
            "2. 45° P2, dams of 20, 40 and 80 mm (Fig. 9)",
            "3. Sensitivities: stiffness, n, lambda",
            "4. Where the depth-integrated model breaks down",
            "5. The Savage–Hutter dam: a bed step of its true height",
            "6. Cost"]
THRESHOLDS = {
    "retained": 3.0,       # points: the acceptance for the DEM's retained mass
    "rest": 1e-3,          # kinetic energy at the end / peak below this: at rest
    "overflow": 1.0,       # % of released mass over the dam top: below = the dam stops the overflow
    "subcritical": 0.5,    # fraction of wetted cells with Fr < 1 in front of the dam: "subcritical"
    "runout_change": 0.05,  # relative spread of the run-out: "little change"
    "retained_change": 3.0,  # points of spread of the retained mass: "little change"
    "near_far": 0.1,       # breakdown fraction near the dam minus far from it: "breaks down near the dam"
    "alpha": 0.1,          # |alpha - 1| above this: not uniform over depth (= compare.alpha_threshold)
    "sh_overflow": 5.0,    # points: the SH's mass over a dam within this of the DEM's: "within" (section 5)
}
THRESHOLD_TEXT = {
    "retained": "DEM retained mass within this many points of the experiment's 17.5 % (the issue's acceptance)",
    "rest": "at rest: DEM kinetic energy at the end below this fraction of its peak",
    "overflow": "a dam stops the overflow: less than this % of the released mass over its top",
    "subcritical": "subcritical in front of the dam: more than this fraction of the wetted cells there has Fr < 1",
    "runout_change": "stiffness changes little: run-out spread below this fraction of its mean",
    "retained_change": "stiffness changes little: retained mass spread below this many points",
    "near_far": "breaks down near the dam: its breakdown fraction exceeds the one far from it by more than this",
    "alpha": "velocity uniform over depth: |alpha - 1| at most this (compare.alpha_threshold)",
    "sh_overflow": "the SH dam lets over what the DEM's does: over-the-top masses within this many points of the "
                   "released mass (a comparison of the two models, not a verdict on the paper)",
}
PAPER_HOURS, PAPER_PARTICLES, PAPER_STEP = 10.0, 40000, 3e-5


def word(ok):
    return "agrees" if ok else "disagrees"


def P(x, nd=1):
    return vm.fmt_pct(x, nd)


def N(x, nd=3, unit=""):
    return vm.fmt_num(x, nd, unit)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def figure(lines, f, *a, caption=""):
    try:
        name = f(*a)
        lines.append(f"![{caption}]({name})" + (f"\n\n*{caption}*" if caption else ""))
    except (Missing, KeyError, IndexError, ValueError) as e:
        lines.append(f"(figure not drawn: {e})")
    lines.append("")
