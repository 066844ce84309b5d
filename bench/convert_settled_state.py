#!/usr/bin/python3
"""Convert a settled.nc / checkpoint.nc of the pre-optimisation DEM (history in 20 slots per
particle, keyed by partner id) to the layout of the half-list kernel (pair history by ids, three
wall slots per particle), so that both kernels can start from the same state (issue #4: the
snapshot at t = 0.84 s against the pre-optimisation code).

    bench/convert_settled_state.py OLD.nc NEW.nc [--perturb METRES]

--perturb moves every particle by that much along x (in the OLD layout too, written next to
NEW.nc as NEW.perturbed-old.nc), to measure how far round-off alone carries the flow apart.
"""
import sys

import numpy as np
from netCDF4 import Dataset

WALL_SLOTS = 3


def main(argv):
    src, dst = argv[1], argv[2]
    perturb = float(argv[argv.index("--perturb") + 1]) if "--perturb" in argv else 0.0
    old = Dataset(src)
    n = old.dimensions["particle"].size
    partner = old["partner"][:].astype(np.int64)  # (particle, slot), walls negative, INT_MIN empty
    spring = old["spring"][:]  # (particle, slot, xyz)
    used = old["slots_used"][:].astype(np.int64)
    ids = old["particle_id"][:].astype(np.int64)
    pairs = {}
    wall_partner = np.full((n, WALL_SLOTS), np.iinfo(np.int32).min, dtype=np.int32)
    wall_spring = np.zeros((n, WALL_SLOTS, 3))
    wall_used = np.zeros(n, dtype=np.int32)
    for i in range(n):
        for k in range(used[i]):
            who = partner[i, k]
            if who < 0:
                if wall_used[i] == WALL_SLOTS:
                    raise SystemExit(f"particle {ids[i]} touches more than {WALL_SLOTS} walls")
                wall_partner[i, wall_used[i]] = who
                wall_spring[i, wall_used[i]] = spring[i, k]
                wall_used[i] += 1
            elif ids[i] < who:  # the pair from the lower id's side
                pairs[(ids[i], who)] = spring[i, k]
    keys = sorted(pairs)
    out = Dataset(dst, "w", format="NETCDF4")
    out.setncatts({a: old.getncattr(a) for a in old.ncattrs()})
    out.setncattr("contacts", np.int64(len(keys)))
    out.createDimension("particle", n)
    out.createDimension("xyz", 3)
    out.createDimension("wall_slot", WALL_SLOTS)
    out.createDimension("contact", max(1, len(keys)))
    out.createDimension("pair", 2)
    for name, var in old.variables.items():
        if name in ("partner", "spring", "slots_used"):
            continue
        v = out.createVariable(name, var.dtype, var.dimensions)
        v.setncatts({a: var.getncattr(a) for a in var.ncattrs()})
        data = var[:]
        if name == "position" and perturb:
            data = data.copy()
            data[:, 0] += perturb
        v[:] = data
    out.createVariable("wall_slots_used", "i4", ("particle",))[:] = wall_used
    out.createVariable("wall_partner", "i4", ("particle", "wall_slot"))[:] = wall_partner
    out.createVariable("wall_spring", "f8", ("particle", "wall_slot", "xyz"))[:] = wall_spring
    cid = np.full((max(1, len(keys)), 2), -1, dtype=np.int32)
    csp = np.zeros((max(1, len(keys)), 3))
    for q, key in enumerate(keys):
        cid[q] = key
        csp[q] = pairs[key]
    out.createVariable("contact_ids", "i4", ("contact", "pair"))[:] = cid
    out.createVariable("contact_spring", "f8", ("contact", "xyz"))[:] = csp
    out.close()
    if perturb:
        twin = dst.replace(".nc", "") + ".perturbed-old.nc"
        o2 = Dataset(twin, "w", format="NETCDF4")
        o2.setncatts({a: old.getncattr(a) for a in old.ncattrs()})
        for name, dim in old.dimensions.items():
            o2.createDimension(name, dim.size)
        for name, var in old.variables.items():
            v = o2.createVariable(name, var.dtype, var.dimensions)
            v.setncatts({a: var.getncattr(a) for a in var.ncattrs()})
            data = var[:]
            if name == "position":
                data = data.copy()
                data[:, 0] += perturb
            v[:] = data
        o2.close()
    print(f"{dst}: {n} particles, {len(keys)} particle contacts, {int(wall_used.sum())} wall contacts")


if __name__ == "__main__":
    main(sys.argv)
