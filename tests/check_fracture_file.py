#!/usr/bin/python3
"""Opens a failure run (`cdem run` with loading.protocol = "failure") with h5py, as a user's
script would: the frames (reference, before_initiation, initiation, final) as H5MD elements with
the per-frame sigma_h, <sigma_h>+ and failed flags, the bonds' state per frame, the Love-Weber
grid per frame, the curve with both the load and what the supports carry, the event log; then
resolves every HDF5 reference of the XDMF companion (particles, bonds as two-node polylines,
the grid) with h5py and checks shapes against the topologies.
Usage: check_fracture_file.py CDEM_BINARY CONFIG WORKDIR"""
import os
import subprocess
import sys

import h5py
import numpy as np

from check_run_file import parse_xdmf, resolve

SMALL = ["--set", "packing.disks=800", "--set", "stress.grid_cell=4", "-q"]


def main():
    cdem, config, workdir = sys.argv[1:4]
    os.makedirs(workdir, exist_ok=True)
    out = os.path.join(workdir, "failure.h5")
    subprocess.run([cdem, "run", config, "-o", out, *SMALL], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        assert f.attrs["cdem_schema"] == "cdem.run"
        frames = f["frames"]
        names = [str(n) for n in frames.attrs["names"]]
        assert names == ["reference", "before_initiation", "initiation", "final"], names
        steps = frames["step"][()]
        assert np.all(np.diff(steps) > 0), steps
        n = f["particles/all/radius"].shape[0]
        bonds = f["bonds/pairs"].shape[0]
        for element in ("position", "stress_hydrostatic", "stress_hydrostatic_positive", "failed"):
            value = f["particles/all"][element]["value"]
            assert value.shape[:2] == (4, n), (element, value.shape)
            assert np.array_equal(f["particles/all"][element]["step"][()], steps), element
        failed = f["particles/all/failed/value"][()]
        # nothing failed before initiation, something at it, more or as much at the end
        assert failed[1].sum() == 0 and failed[2].sum() >= 1 and failed[3].sum() >= failed[2].sum()
        state = frames["bond_state"][()]
        assert state.shape == (4, bonds)
        assert state[:3].sum() <= state[3].sum() and np.array_equal(state[3], f["bonds/state"][()])
        positive = f["particles/all/stress_hydrostatic_positive/value"][()]
        assert np.all(positive >= 0) and positive[1].max() > 0
        # the disks that failed at initiation carried the highest sigma_h of that frame
        hydro = f["particles/all/stress_hydrostatic/value"][()]
        first = failed[2] > 0
        assert hydro[2][first].min() >= np.percentile(hydro[2], 99), "initiation not at the peak"
        grid = f["mesoscale/grid/hydrostatic_positive"]
        assert grid.shape[0] == 4 and grid.attrs["unit"] == "Pa" and grid[0].max() == 0.0
        curve = f["curve"]
        assert curve["support_load"].shape == curve["load"].shape
        peak = int(np.argmax(curve["load"][()]))
        assert curve["support_load"][peak] > 0
        assert f["events/kind"].shape[0] >= failed[3].sum()
    check_xdmf(out[:-3] + ".xdmf", workdir, n, bonds)
    print("h5py reads", out, "with", n, "disks and 4 frames, and its XDMF resolves: OK")


def check_xdmf(xdmf, workdir, n, bonds):
    _, grids, resolved = parse_xdmf(xdmf, workdir)
    assert set(grids) == {"particles", "bonds", "mesoscale_grid"}, set(grids)
    for name, grid in grids.items():
        assert grid.get("CollectionType") == "Temporal" and len(grid.findall("Grid")) == 4, name
    for frame in grids["particles"].findall("Grid"):
        assert resolve(frame.find("Geometry/DataItem"), workdir).shape == (n, 2)
        names = {a.get("Name") for a in frame.findall("Attribute")}
        assert {"stress_hydrostatic_positive", "failed", "radius", "species"} <= names, names
    for frame in grids["bonds"].findall("Grid"):
        topology = frame.find("Topology")
        assert topology.get("TopologyType") == "Polyline" and topology.get("NodesPerElement") == "2"
        pairs = resolve(topology.find("DataItem"), workdir)
        assert pairs.shape == (bonds, 2) and pairs.min() >= 0 and pairs.max() < n
        assert resolve(frame.find("Geometry/DataItem"), workdir).shape == (n, 2)
        for attribute in frame.findall("Attribute"):
            assert resolve(attribute.find("DataItem"), workdir).shape == (bonds,)
    for frame in grids["mesoscale_grid"].findall("Grid"):
        ny, nx = (int(d) - 1 for d in frame.find("Topology").get("Dimensions").split())
        for attribute in frame.findall("Attribute"):
            values = resolve(attribute.find("DataItem"), workdir)
            assert values.shape == (ny, nx) and np.all(np.isfinite(values))
    print("XDMF", os.path.basename(xdmf), ":", resolved, "HDF5 references resolved")


if __name__ == "__main__":
    main()
