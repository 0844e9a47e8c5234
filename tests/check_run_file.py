#!/usr/bin/python3
"""Opens a `cdem run` output with h5py, as a user's script would, and checks the H5MD skeleton
and cdem's groups (names of io/layout.hpp). Usage: check_run_file.py CDEM_BINARY CONFIG WORKDIR"""
import os
import subprocess
import sys

import xml.etree.ElementTree as ElementTree

import h5py
import numpy as np


def main():
    cdem, config, workdir = sys.argv[1:4]
    os.makedirs(workdir, exist_ok=True)
    out = os.path.join(workdir, "run.h5")
    small = ["--set", "specimen.columns=8", "--set", "specimen.rows=5",
             "--set", "loading.steps=500", "--set", "loading.relax_steps=500", "-q"]
    subprocess.run([cdem, "run", config, "-o", out, *small], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        assert f.attrs["cdem_schema"] == "cdem.run", f.attrs["cdem_schema"]
        assert int(f.attrs["cdem_schema_version"]) == 1
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        assert "name" in f["h5md/author"].attrs and "version" in f["h5md/creator"].attrs
        position = f["particles/all/position"]
        n = f["particles/all/radius"].shape[0]
        assert position["value"].shape == (2, n, 2), position["value"].shape
        assert position["step"].shape == (2,) and position["time"].shape == (2,)
        assert f["particles/all/box"].attrs["dimension"][0] == 2
        curve = f["curve"]
        assert curve["stress"].attrs["unit"] == "Pa"
        assert curve["stress"].shape == curve["strain"].shape == curve["step"].shape
        assert f["summary"].attrs["youngs_modulus"] > 0
        for name in ("stress_xx", "stress_xy", "stress_yy", "stress_hydrostatic",
                     "stress_hydrostatic_positive"):
            assert f["particles/all"][name].shape == (n,), name
        assert abs(f["summary"].attrs["volume_average_ratio"] - 1.0) < 0.05
        grid = f["mesoscale/grid"]
        assert grid["hydrostatic"].shape == grid["area"].shape and grid.attrs["cell"] > 0
        assert "[loading]" in f["config"].attrs["toml"]
    check_xdmf(out[:-3] + ".xdmf", workdir, n)
    print("h5py reads", out, "with", n, "disks, and its XDMF resolves: OK")


def resolve(item, workdir):
    """The array an XDMF DataItem stands for: an HDF reference or a hyperslab of one."""
    dims = tuple(int(d) for d in item.get("Dimensions").split())
    if item.get("ItemType") == "HyperSlab":
        selection, source = list(item)
        start, stride, count = np.array(selection.text.split(), dtype=int).reshape(3, -1)
        data = resolve(source, workdir)
        index = tuple(slice(b, b + c * s, s) for b, s, c in zip(start, stride, count))
        return data[index].reshape(dims)
    assert item.get("Format") == "HDF", item.attrib
    name, path = item.text.strip().split(":", 1)
    with h5py.File(os.path.join(workdir, name), "r") as f:
        data = f[path][()]
    assert data.shape == dims, (path, data.shape, dims)
    return data


def check_xdmf(xdmf, workdir, n):
    """Every DataItem of the XDMF companion resolves to an array of the declared shape."""
    root = ElementTree.parse(xdmf).getroot()
    grids = root.findall("./Domain/Grid/Grid")
    assert len(grids) == 2, len(grids)
    for grid in grids:
        assert int(grid.find("Topology").get("NumberOfElements")) == n
        xy = resolve(grid.find("Geometry/DataItem"), workdir)
        assert xy.shape == (n, 2), xy.shape
        for attribute in grid.findall("Attribute"):
            values = resolve(attribute.find("DataItem"), workdir)
            assert values.shape[0] == n, (attribute.get("Name"), values.shape)
            assert np.all(np.isfinite(values)), attribute.get("Name")


if __name__ == "__main__":
    main()
