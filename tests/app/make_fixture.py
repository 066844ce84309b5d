#!/usr/bin/python3
"""Write small synthetic dem.nc, sh.nc and compare.nc with the names of the output contracts
(README "Output files") into DIR, for the tests of `chuteflow report` and the sweep summary.
The fields are made up (a Gaussian heap sliding down a 40 degree chute), not physics.

usage: make_fixture.py DIR [--without FILE ...] [--drop VAR ...] [--end-time T] [--seed N]
(and the closure's files: DIR/closure.nc and DIR/closure/{sh.nc,compare.nc}, the second SH run;
--without closure leaves them out)
(--drop dem.dam_force_s / sh.dam_force_s drops the dam force of one file: as before the solvers
wrote it)
"""
import argparse
import math
import os
import shutil

import numpy as np
from netCDF4 import Dataset

CASE = """name = "chiou40_P1_h80"
description = "synthetic fixture"
[chute]
shape = "profile"
inclination_deg = 40.0
upper_length = 0.9335
transition_length = 0.1465
runout_length = 0.835
width = 1.1
side_walls = true
[release]
kind = "cap"
cap_position = 0.3095
cap_radius = 0.1
[dam]
position = 0.65
height = 0.08
width = 0.16
thickness = 0.01
[material]
density = 2900.0
internal_friction_deg = 35.0
basal_friction_deg = 25.0
restitution = 0.75
[output]
end_time = {end}
interval = 0.02
[dem]
normal_stiffness = 1200.0
rolling = "constraint"
rolling_exponent = 0.75
retarding_time = 0.01
threads = 1
[sh]
cells_s = 40
cells_y = 12
scheme = "noc"
limiter = "minmod"
"""


def attrs(ds, title, end):
    ds.Conventions = "CF-1.10"
    ds.title = title
    ds.source = "chuteflow 0.1.0 (git fixture)"
    ds.case = CASE.format(end=end)
    ds.case_name = "chiou40_P1_h80"


def var(ds, name, dims, units, long_name, dtype="f8"):
    v = ds.createVariable(name, dtype, dims)
    v.units = units
    v.long_name = long_name
    return v


def profile(s):
    z0, l1, l2 = np.deg2rad(40.0), 0.9335, 0.1465
    zeta = np.where(s < l1, z0, np.where(s < l1 + l2, z0 * (1 - (s - l1) / l2), 0.0))
    ds = np.gradient(s)
    return np.cumsum(np.cos(zeta) * ds), -np.cumsum(np.sin(zeta) * ds)


def heap(t, s, y):
    front = 0.31 + 0.9 * min(t, 1.5)
    return 0.02 * np.exp(-((s[None, :] - front) / 0.12) ** 2 - (y[:, None] / 0.25) ** 2)


def write(d, args):
    end = args.end_time
    times = np.array(sorted({0.0, 0.28, 0.56, 0.84, 1.8, end} - {t for t in [1.8] if t > end} | {end}))
    times = times[times <= end + 1e-12]
    s = (np.arange(40) + 0.5) * 1.915 / 40
    y = -0.55 + (np.arange(12) + 0.5) * 1.1 / 12
    X, Z = profile(s)
    nt, ny, ns = len(times), len(y), len(s)
    h = np.array([heap(t, s, y) for t in times])
    u = np.where(h > 1e-4, 1.5, 0.0) + 0 * h
    rng = np.random.default_rng(args.seed)
    drop = set(args.drop)

    def keep(name):
        return name not in drop

    if "sh.nc" not in args.without:
        with Dataset(os.path.join(d, "sh.nc"), "w") as ds:
            attrs(ds, "chuteflow Savage-Hutter simulation", end)
            ds.createDimension("time", None), ds.createDimension("y", ny), ds.createDimension("s", ns)
            var(ds, "time", ("time",), "s", "time")[:] = times
            var(ds, "s", ("s",), "m", "distance along the chute")[:] = s
            var(ds, "y", ("y",), "m", "cross-slope coordinate")[:] = y
            if keep("X"):
                var(ds, "X", ("s",), "m", "lab x of the surface")[:] = X
            if keep("Z"):
                var(ds, "Z", ("s",), "m", "lab z of the surface")[:] = Z
            for n, val, un in (("h", h, "m"), ("u", u, "m s-1"), ("v", 0 * u, "m s-1"), ("froude", 5 * u * np.sqrt(h), "1")):
                if keep(n):
                    var(ds, n, ("time", "y", "s"), un, n)[:] = val
            var(ds, "b", ("y", "s"), "m", "bed elevation")[:] = np.zeros((ny, ns))
            solid = np.zeros((ny, ns), "i1")
            solid[np.abs(y) < 0.08, :][:, (s > 0.65) & (s < 0.66)] = 1
            var(ds, "solid", ("y", "s"), "1", "solid cell", "i1")[:] = solid
            mass = 10.0 * np.ones(nt)
            impact = np.clip(times - 0.3, 0, None)  # the heap reaches the dam at 0.3 s
            for n, val, un in (("dam_force_s", 40 * impact * np.exp(-2 * impact) + 2 * (impact > 0), "N"),
                               ("mass_over_dam", 0.4 * impact, "kg")):
                if keep("sh." + n):
                    var(ds, n, ("time",), un, n)[:] = val
            for n, val in (("mass", mass), ("mass_outflow", 0 * mass), ("mass_retained", 1.6 * (times > 0.5)),
                           ("front_s", 0.41 + 0.9 * np.minimum(times, 1.5)), ("time_step", 1e-4 * np.ones(nt))):
                var(ds, n, ("time",), "kg" if "mass" in n else "m" if n == "front_s" else "s", n)[:] = val

    if "dem.nc" not in args.without:
        npart = 200
        with Dataset(os.path.join(d, "dem.nc"), "w") as ds:
            attrs(ds, "chuteflow DEM simulation", end)
            ds.time_step = 3.16e-5
            ds.particle_count = npart
            ds.createDimension("time", None), ds.createDimension("particle", npart)
            var(ds, "time", ("time",), "s", "time")[:] = times
            var(ds, "diameter", ("particle",), "m", "diameter")[:] = rng.uniform(0.004, 0.006, npart)
            var(ds, "mass", ("particle",), "kg", "mass")[:] = 0.05 * np.ones(npart)
            ps = np.array([0.31 + 0.9 * min(t, 1.5) + 0.1 * rng.standard_normal(npart) for t in times])
            py = 0.2 * rng.standard_normal((nt, npart))
            pn = 0.01 * rng.random((nt, npart))
            for n, val in (("x", ps), ("y", py), ("z", -ps * 0.6), ("u", 1.5 + 0 * ps), ("v", 0 * ps),
                           ("w", 0 * ps), ("s", ps), ("n", pn)):
                if keep(n):
                    var(ds, n, ("time", "particle"), "m" if n in "xyzsn" else "m s-1", n, "f4")[:] = val
            var(ds, "active", ("time", "particle"), "1", "on the chute", "i1")[:] = np.ones((nt, npart), "i1")
            impact = np.clip(times - 0.3, 0, None)
            for n, val in (("dam_force_s", 50 * impact * np.exp(-2 * impact) + 2.5 * (impact > 0)),
                           ("dam_force_y", 0 * impact), ("dam_force_n", -1.0 * (impact > 0))):
                if keep("dem." + n):
                    var(ds, n, ("time",), "N", n)[:] = val
            for n, val in (("kinetic_energy", np.ones(nt)), ("mass_on_chute", 10 * np.ones(nt)),
                           ("mass_retained", 1.75 * (times > 0.5)), ("front_s", 0.45 + 0.9 * np.minimum(times, 1.5))):
                var(ds, n, ("time",), "J" if n == "kinetic_energy" else "kg" if "mass" in n else "m", n)[:] = val

    if "compare.nc" not in args.without:
        stations = np.array([0.5, 0.64, 1.2])
        layers = (np.arange(8) + 0.5) * 0.005
        with Dataset(os.path.join(d, "compare.nc"), "w") as ds:
            attrs(ds, "chuteflow comparison: DEM coarse-grained onto the Savage-Hutter grid", end)
            for k, v in (("runout_dem", 1.76), ("runout_sh", 1.70), ("deposit_jaccard", 0.8),
                         ("protected_area_dem", 0.21), ("protected_area_sh", 0.18), ("dam_shadow_area", 0.048),
                         ("final_time", end), ("runout_dem_p99", 1.71), ("dem_particles_at_rest", 150.0),
                         ("mass_left_chute_dem", 0.5)):
                setattr(ds, k, v)
            ds.createDimension("time", None), ds.createDimension("y", ny), ds.createDimension("s", ns)
            ds.createDimension("station", len(stations)), ds.createDimension("layer", len(layers))
            var(ds, "time", ("time",), "s", "time")[:] = times
            var(ds, "s", ("s",), "m", "distance along the chute")[:] = s
            var(ds, "y", ("y",), "m", "cross-slope coordinate")[:] = y
            var(ds, "station_s", ("station",), "m", "s of the side-view profile station (on y = 0)")[:] = stations
            hd = 1.1 * h
            fields = {"h_dem": hd, "h_sh": h, "u_dem": 0.9 * u, "u_sh": u, "froude_dem": 4 * u * np.sqrt(hd),
                      "froude_surface_dem": 4.5 * u * np.sqrt(hd), "froude_sh": 5 * u * np.sqrt(h),
                      "dh": hd - h, "du": -0.1 * u, "dfroude": -u * np.sqrt(h), "alpha_dem": 1.0 + 0.05 * (h > 1e-4),
                      "pressure_ratio_dem": 1.0 + 0 * h}
            for n, val in fields.items():
                if keep(n):
                    var(ds, n, ("time", "y", "s"), "1" if "froude" in n or "alpha" in n or "ratio" in n else "m", n)[:] = val
            if keep("breakdown"):
                bd = var(ds, "breakdown", ("time", "y", "s"), "1", "breakdown indicators", "i1")
                bd.flag_masks = np.array([1, 2, 4], "i1")
                bd.flag_meanings = "steep_surface non_hydrostatic non_plug_profile"
                bits = ((hd > 0.005) * 1 + (np.abs(s[None, None, :] - 0.65) < 0.1) * 2 + (hd > 0.015) * 4)
                bd[:] = bits.astype("i1")
            for n, val in (("mass_retained_dem", 1.75 * (times > 0.5)), ("mass_retained_sh", 1.6 * (times > 0.5)),
                           ("front_s_dem", 0.45 + 0.9 * np.minimum(times, 1.5)),
                           ("front_s_sh", 0.41 + 0.9 * np.minimum(times, 1.5)),
                           ("l1_h", 0.002 * np.ones(nt)), ("l1_u", 0.1 * np.ones(nt)),
                           ("breakdown_fraction_near_dam", 0.3 * np.ones(nt)), ("breakdown_fraction_far", 0.05 * np.ones(nt))):
                var(ds, n, ("time",), "1", n)[:] = val
            pu = np.ones((nt, len(stations), len(layers))) * (1.0 + 10 * layers)[None, None, :]
            if keep("profile_u"):
                var(ds, "profile_u", ("time", "station", "layer"), "m s-1", "DEM downslope velocity")[:] = pu
            if keep("profile_n"):
                var(ds, "profile_n", ("time", "station", "layer"), "m", "height of the layer centre")[:] = \
                    np.ones((nt, len(stations), 1)) * layers[None, None, :]
            if keep("profile_density"):
                var(ds, "profile_density", ("time", "station", "layer"), "kg m-3", "DEM bulk density")[:] = 1700 + 0 * pu


def write_closure(d, rng):
    """closure.nc (the fit's samples and results, core/netcdf_closure.hpp) and closure/ with the second SH
    run: sh.nc and compare.nc of the fixture with a smaller depth error and dam force."""
    n = 400
    h = rng.uniform(0.01, 0.05, n)
    fr = rng.uniform(0.2, 3.0, n)
    moving = (np.arange(n) % 4 != 0).astype(float)
    t1, t2, beta, L, gamma = math.tan(math.radians(21.0)), math.tan(math.radians(33.0)), 0.136, 0.003, 0.77
    law = np.where(moving > 0, t1 + (t2 - t1) / (beta * h / (L * (fr + gamma)) + 1), t1 + (t2 - t1) / (1 + h / L))
    mu = law + 0.03 * rng.standard_normal(n)
    with Dataset(os.path.join(d, "closure.nc"), "w") as ds:
        attrs(ds, "chuteflow closure", 2.0)
        ds.createDimension("sample", n)
        for name, val, un in (("sample_h", h, "m"), ("sample_froude", fr, "1"), ("sample_mu_eff", mu, "1"),
                              ("sample_weight", 1000 * h, "kg m-2"), ("sample_moving", moving, "1"),
                              ("sample_mu_law", law, "1")):
            var(ds, name, ("sample",), un, name, "f4")[:] = val
        for name, val, un in (("pouliquen_delta1_deg", 21.0, "degree"), ("pouliquen_delta2_deg", 33.0, "degree"),
                              ("pouliquen_beta", beta, "1"), ("pouliquen_L", L, "m"), ("pouliquen_gamma", gamma, "1"),
                              ("rms_law", 0.03, "1"), ("mu_constant", 0.5, "1"), ("rms_constant", 0.06, "1"),
                              ("loss_scale", 0.03, "1"), ("k_extension", 0.8, "1"), ("k_compression", 2.1, "1"),
                              ("k_active", 0.5, "1"), ("k_passive", 3.2, "1"), ("alpha_mean", 1.05, "1"),
                              ("pressure_ratio_mean", 0.97, "1"), ("min_depth", 0.01, "m"),
                              ("h_stop_incline", float("nan"), "m"), ("beta_fixed", 0.0, "1")):
            var(ds, name, (), un, name)[...] = val
    sub = os.path.join(d, "closure")
    os.makedirs(sub, exist_ok=True)
    for f in ("sh.nc", "compare.nc"):
        if os.path.exists(os.path.join(d, f)):
            shutil.copy(os.path.join(d, f), os.path.join(sub, f))
    if os.path.exists(os.path.join(sub, "compare.nc")):
        with Dataset(os.path.join(sub, "compare.nc"), "a") as ds:
            ds["l1_h"][:] = 0.7 * ds["l1_h"][:]
            ds.runout_sh = 1.73
    if os.path.exists(os.path.join(sub, "sh.nc")):
        with Dataset(os.path.join(sub, "sh.nc"), "a") as ds:
            if "dam_force_s" in ds.variables:
                ds["dam_force_s"][:] = 1.1 * ds["dam_force_s"][:]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dir")
    p.add_argument("--without", nargs="*", default=[])
    p.add_argument("--drop", nargs="*", default=[])
    p.add_argument("--end-time", type=float, default=2.0)
    p.add_argument("--seed", type=int, default=1)
    args = p.parse_args()
    os.makedirs(args.dir, exist_ok=True)
    write(args.dir, args)
    if "closure" not in args.without:
        write_closure(args.dir, np.random.default_rng(args.seed))


if __name__ == "__main__":
    main()
