"""Shared pieces of the report scripts (scripts/report.py): reading a run directory's netCDF
files, and drawing and HTML helpers."""
import base64
import html
import io
import math
import os
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
from netCDF4 import Dataset  # noqa: E402

SNAPSHOTS = [0.28, 0.56, 0.84, 1.8]  # paper Fig. 8, plus the last time
DPI = 90


class Missing(Exception):
    """A file or variable a section needs is not there."""


class Run:
    """The netCDF files of one run directory, opened when present."""

    def __init__(self, d):
        self.dir = d
        self.files = {}
        self.errors = {}
        for name in ("dem", "sh", "compare"):
            path = os.path.join(d, name + ".nc")
            if not os.path.exists(path):
                continue
            try:
                self.files[name] = Dataset(path)
            except OSError as e:
                self.errors[name] = str(e)
        self.case = {}
        for name in ("compare", "sh", "dem"):  # compare's case is the most complete
            if name in self.files and "case" in self.files[name].ncattrs():
                try:
                    self.case = tomllib.loads(self.files[name].getncattr("case"))
                    break
                except tomllib.TOMLDecodeError:
                    pass
        self.times_file = {}
        tf = os.path.join(d, "run_times.toml")
        if os.path.exists(tf):
            try:
                with open(tf, "rb") as f:
                    self.times_file = tomllib.load(f)
            except (OSError, tomllib.TOMLDecodeError):
                pass

    def ds(self, name):
        if name not in self.files:
            why = self.errors.get(name, "not found")
            raise Missing(f"{name}.nc ({why})")
        return self.files[name]

    def has(self, name, *vars_):
        return name in self.files and all(v in self.files[name].variables for v in vars_)

    def var(self, name, v, index=None):
        ds = self.ds(name)
        if v not in ds.variables:
            raise Missing(f"variable {v} in {name}.nc")
        x = ds.variables[v]
        data = x[:] if index is None else x[index]
        return np.ma.filled(np.ma.asarray(data, dtype=float), np.nan)

    def time(self, name):
        return self.var(name, "time")

    def get(self, section, key, default=None):
        return self.case.get(section, {}).get(key, default)


def nearest(times, t):
    return int(np.argmin(np.abs(np.asarray(times) - t)))


def snapshot_indices(times):
    """Indices of the paper's Fig. 8 times that were reached, and of the last record."""
    out = []
    for t in SNAPSHOTS:
        if len(times) and t <= times[-1] + 1e-9:
            i = nearest(times, t)
            if i not in out:
                out.append(i)
    if len(times) and len(times) - 1 not in out:
        out.append(len(times) - 1)
    return out


def profile_xz(run, s):
    """Lab x, z of the surface: sh.nc X, Z, or integrated from the case's zeta(s)."""
    if run.has("sh", "X", "Z"):
        return run.var("sh", "X"), run.var("sh", "Z")
    z0 = math.radians(run.get("chute", "inclination_deg", 40.0))
    l1 = run.get("chute", "upper_length", 0.9335)
    l2 = run.get("chute", "transition_length", 0.1465)
    zeta = np.where(s < l1, z0, np.where(s < l1 + l2, z0 * (1 - (s - l1) / max(l2, 1e-12)), 0.0))
    ds = np.gradient(s) if len(s) > 1 else np.ones_like(s)
    return np.cumsum(np.cos(zeta) * ds), -np.cumsum(np.sin(zeta) * ds)


def grid(run):
    for name in ("compare", "sh"):
        if run.has(name, "s", "y"):
            return run.var(name, "s"), run.var(name, "y")
    raise Missing("the grid coordinates s, y (compare.nc or sh.nc)")


def save(fig, run, name):
    os.makedirs(os.path.join(run.dir, "figures"), exist_ok=True)
    path = os.path.join(run.dir, "figures", name + ".png")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    data = buf.getvalue()
    tmp = path + f".tmp{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)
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


def table(rows, header):
    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in header) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>")
    return "\n".join(out) + "</table>"


def fmt(x):
    if isinstance(x, float):
        return f"{x:.4g}"
    return str(x)


def dry_depth(run):
    return run.get("sh", "dry_depth", 1e-4)


def scalar_attrs(ds):
    out = {}
    for k in ds.ncattrs():
        v = ds.getncattr(k)
        if isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool):
            out[k] = float(v)
        elif isinstance(v, np.ndarray) and v.size == 1 and v.dtype.kind in "if":
            out[k] = float(v.item())
    return out


def pair_name(k):
    for tag in ("dem", "sh"):
        for pat in (f"_{tag}_", f"_{tag}"):
            if pat in k and (pat.endswith("_") or k.endswith(pat)):
                return k.replace(pat, "_" if pat.endswith("_") else "", 1), tag
        if k.startswith(tag + "_"):
            return k[len(tag) + 1:], tag
    return k, None


CSS = """body{font-family:sans-serif;max-width:1200px;margin:auto;padding:1em;color:#222}
img{max-width:100%;display:block;margin:0.5em 0}table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}th{background:#eee}
.missing{color:#a33;background:#fee;padding:0.4em}nav a{margin-right:1em}"""


def write_html(path, title, body):
    tmp = path + f".tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
                f"<style>{CSS}</style></head><body>{body}</body></html>\n")
    os.replace(tmp, path)
