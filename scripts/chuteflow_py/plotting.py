"""Drawing helpers of the report and the validation document: matplotlib (Agg) set up once, a
figure saved as a PNG file and as an embedded <img>, the map axes of the chute. Imports no other
module of this package: a `run` argument is anything with `.dir`, `.case`, `.get()` and
`.var()` (chuteflow_py.rundata.Run)."""
import base64
import html
import io
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.layout_engine import ConstrainedLayoutEngine  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from .page import write_atomic  # noqa: E402

DPI = 90


def save(fig, run, name):
    os.makedirs(os.path.join(run.dir, "figures"), exist_ok=True)
    path = os.path.join(run.dir, "figures", name + ".png")
    buf = io.BytesIO()
    # A figure with the constrained layout already fits its artists inside itself: its layout is
    # solved once and kept, and the figure drawn once. Saving it with the layout engine on, or
    # cropped ("tight"), would draw it twice and solve the layout at each.
    constrained = isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine)
    if constrained:
        fig.get_layout_engine().execute(fig)
        fig.set_layout_engine(None)
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches=None if constrained else "tight")
    plt.close(fig)
    data = buf.getvalue()
    write_atomic(path, data)
    return f'<img alt="{html.escape(name)}" src="data:image/png;base64,{base64.b64encode(data).decode()}">'


def outline_dam(ax, run, color="k"):
    if "dam" not in run.case:
        return
    p, t = run.get("dam", "position", 0.65), run.get("dam", "thickness", 0.01)
    w = run.get("dam", "width", 0.16)
    ax.add_patch(Rectangle((p, -w / 2), t, w, fill=False, ec=color, lw=1.2))


def map_axes(ax, run, s, y, title):
    hs = 0.5 * (s[1] - s[0]) if len(s) > 1 else 0.01
    hy = 0.5 * (y[1] - y[0]) if len(y) > 1 else 0.5 * run.get("chute", "width", 1.1)
    ax.set_xlim(s[0] - hs, s[-1] + hs)
    ax.set_ylim(y[0] - hy, y[-1] + hy)
    ax.set_facecolor((0.93, 0.93, 0.93))
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    outline_dam(ax, run)


def pmesh(ax, s, y, z, **kw):
    return ax.pcolormesh(s, y, np.ma.masked_invalid(z), shading="nearest", **kw)




def froude_cmap():
    cmap = plt.get_cmap("plasma").copy()
    cmap.set_under("white")  # subcritical, as in the paper's Fig. 11
    cmap.set_bad((0.9, 0.9, 0.9))  # dry
    return cmap


def dem_top(ax, run, i):
    """Particles of record i seen from above, coloured by speed (the active ones only)."""
    sp = [run.var("dem", v, i) for v in ("u", "v", "w")]
    speed = np.sqrt(sum(c * c for c in sp))
    ps, py = run.var("dem", "s", i), run.var("dem", "y", i)
    if run.has("dem", "active"):
        on = run.var("dem", "active", i) > 0
        ps, py, speed = ps[on], py[on], speed[on]
    return ax.scatter(ps, py, c=speed, s=1.5, cmap="viridis", vmin=0, vmax=max(3.0, np.nanmax(speed, initial=0)))
