#!/usr/bin/python3
"""Opens a `cdem run` output with h5py, as a user's script would, and checks the H5MD skeleton
and cdem's groups (names of io/layout.hpp); then parses the XDMF companion (there is no ParaView
here), resolves every HDF5 reference in it with h5py and checks shapes and counts: the particle
frames, the square grid (2DRectMesh) and the Voronoi polygons (Mixed topology) with their
cell-centred stresses. Usage: check_run_file.py CDEM_BINARY CONFIG WORKDIR"""
import os
import subprocess
import sys

import xml.etree.ElementTree as ElementTree

import h5py
import numpy as np


SMALL = ["--set", "specimen.columns=12", "--set", "specimen.rows=7",
         "--set", "loading.steps=500", "--set", "loading.relax_steps=500",
         "--set", "stress.grid_cell=3", "--set", "stress.voronoi_cell=3", "-q"]
STRESSES = ("xx", "xy", "yy", "hydrostatic", "hydrostatic_positive")


def main():
    cdem, config, workdir = sys.argv[1:4]
    os.makedirs(workdir, exist_ok=True)
    out = os.path.join(workdir, "run.h5")
    subprocess.run([cdem, "run", config, "-o", out, *SMALL], check=True, stdout=subprocess.DEVNULL)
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
            assert f["particles/all"][name].attrs["unit"] == "Pa", name
        assert abs(f["summary"].attrs["volume_average_ratio"] - 1.0) < 0.05
        check_volumes(f, n)
        check_mesoscale(f)
        assert "[loading]" in f["config"].attrs["toml"]
    check_xdmf(out[:-3] + ".xdmf", workdir, n)
    # The other particle volume convention: radical Voronoi cells of the final frame.
    voronoi = os.path.join(workdir, "voronoi.h5")
    subprocess.run([cdem, "run", config, "-o", voronoi, *SMALL, "--set",
                    "stress.particle_volume=voronoi"], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as a, h5py.File(voronoi, "r") as b:
        va, vb = a["particles/all/volume"][()], b["particles/all/volume"][()]
        assert not np.allclose(va, vb), "the conventions give the same volumes"
        assert abs(vb.sum() / va.sum() - 1.0) < 1e-3, (vb.sum(), va.sum())  # final vs initial box
        for name in ("xx", "xy", "yy"):  # Σ V_i σ_i does not depend on the convention
            sa = (va * a["particles/all/stress_" + name][()]).sum()
            sb = (vb * b["particles/all/stress_" + name][()]).sum()
            assert abs(sa - sb) <= 1e-9 * abs(sa) + 1e-12, (name, sa, sb)
    check_xdmf(voronoi[:-3] + ".xdmf", workdir, n)
    print("h5py reads", out, "with", n, "disks, and its XDMF resolves: OK")


def check_volumes(f, n):
    """V_i per disk, positive, summing to the bounding box's volume (compacity convention)."""
    volume = f["particles/all/volume"]
    assert volume.shape == (n,) and volume.attrs["unit"] == "m^3"
    assert np.all(volume[()] > 0)
    box = f["summary"].attrs["width"] * f["summary"].attrs["height"]  # thickness 1 m
    assert abs(volume[()].sum() / box - 1.0) < 1e-12, (volume[()].sum(), box)


def polygon_area(xy):
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


def check_mesoscale(f):
    """Both tessellations tile the bounding box and carry σ_h and ⟨σ_h⟩₊ per cell."""
    box = f["summary"].attrs["width"] * f["summary"].attrs["height"]
    grid = f["mesoscale/grid"]
    ny, nx = grid["area"].shape
    assert grid.attrs["cell"] > 0 and nx > 1 and ny > 1, (nx, ny)
    for name in (*STRESSES, "area"):
        assert grid[name].shape == (ny, nx), name
        assert grid[name].attrs["unit"] == ("m^2" if name == "area" else "Pa"), name
    xn, yn = grid["x_nodes"][()], grid["y_nodes"][()]
    assert xn.shape == (nx + 1,) and yn.shape == (ny + 1,)
    assert np.all(np.diff(xn) > 0) and np.all(np.diff(yn) > 0)
    assert xn[0] == grid.attrs["x0"] and yn[0] == grid.attrs["y0"]
    assert np.allclose(np.outer(np.diff(yn), np.diff(xn)), grid["area"][()], rtol=1e-12)
    assert abs(grid["area"][()].sum() / box - 1.0) < 1e-12
    h = grid["hydrostatic"][()]
    assert np.allclose(h, 0.5 * (grid["xx"][()] + grid["yy"][()]), rtol=1e-15)
    assert np.array_equal(grid["hydrostatic_positive"][()], np.maximum(h, 0.0))

    voronoi = f["mesoscale/voronoi"]
    cells = voronoi["seeds"].shape[0]
    assert cells > 3 and voronoi["seeds"].shape == (cells, 2)
    for name in (*STRESSES, "area"):
        assert voronoi[name].shape == (cells,), name
        assert voronoi[name].attrs["unit"] == ("m^2" if name == "area" else "Pa"), name
    offsets, vertices = voronoi["offsets"][()], voronoi["vertices"][()]
    assert offsets.shape == (cells + 1,) and offsets[0] == 0
    assert offsets[-1] == vertices.shape[0] and np.all(np.diff(offsets) >= 3)
    area = voronoi["area"][()]
    for c in range(cells):
        assert abs(polygon_area(vertices[offsets[c]:offsets[c + 1]]) - area[c]) <= 1e-9 * area[c]
    assert abs(area.sum() / box - 1.0) < 1e-12
    h = voronoi["hydrostatic"][()]
    assert np.array_equal(voronoi["hydrostatic_positive"][()], np.maximum(h, 0.0))
    # Both scales carry the same Σ |Ω_c| σ_c (= Σ V_i σ_i): the Love–Weber sum rule.
    volume = f["particles/all/volume"][()]
    scale = np.abs(volume * f["particles/all/stress_xx"][()]).sum()
    for name in ("xx", "xy", "yy"):
        particle = (volume * f["particles/all/stress_" + name][()]).sum()
        for group in (grid, voronoi):
            cell = (group["area"][()] * group[name][()]).sum()
            assert abs(cell - particle) <= 1e-9 * scale, (name, cell, particle)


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


def parse_xdmf(xdmf, workdir):
    """The XDMF tree, its top-level grids by name, and how many HDF DataItems it has; every one
    of them resolves to an array of its declared shape."""
    root = ElementTree.parse(xdmf).getroot()
    resolved = 0
    for item in root.iter("DataItem"):
        if item.get("Format") == "HDF":
            resolve(item, workdir)
            resolved += 1
    return root, {grid.get("Name"): grid for grid in root.findall("./Domain/Grid")}, resolved


def check_xdmf(xdmf, workdir, n):
    """Every HDF DataItem of the XDMF companion resolves to an array of its declared shape; the
    particle frames, the grid and the polygons are consistent with their topologies."""
    root, grids, resolved = parse_xdmf(xdmf, workdir)
    assert set(grids) == {"particles", "mesoscale_grid", "mesoscale_voronoi"}, set(grids)

    frames = grids["particles"].findall("Grid")
    assert grids["particles"].get("CollectionType") == "Temporal" and len(frames) == 2
    for grid in frames:
        assert int(grid.find("Topology").get("NumberOfElements")) == n
        xy = resolve(grid.find("Geometry/DataItem"), workdir)
        assert xy.shape == (n, 2), xy.shape
        names = set()
        for attribute in grid.findall("Attribute"):
            values = resolve(attribute.find("DataItem"), workdir)
            assert values.shape[0] == n, (attribute.get("Name"), values.shape)
            assert np.all(np.isfinite(values)), attribute.get("Name")
            names.add(attribute.get("Name"))
        assert {"stress_hydrostatic_positive", "volume", "radius"} <= names, names

    grid = grids["mesoscale_grid"]
    topology = grid.find("Topology")
    assert topology.get("TopologyType") == "2DRectMesh"
    nodes_y, nodes_x = (int(d) for d in topology.get("Dimensions").split())
    geometry = grid.find("Geometry")
    assert geometry.get("GeometryType") == "VXVY"
    vx, vy = (resolve(item, workdir) for item in geometry.findall("DataItem"))
    assert vx.shape == (nodes_x,) and vy.shape == (nodes_y,), (vx.shape, vy.shape)
    check_cell_attributes(grid, workdir, (nodes_y - 1, nodes_x - 1))

    grid = grids["mesoscale_voronoi"]
    topology = grid.find("Topology")
    assert topology.get("TopologyType") == "Mixed"
    cells = int(topology.get("NumberOfElements"))
    connectivity = resolve(topology.find("DataItem"), workdir)
    geometry = grid.find("Geometry")
    assert geometry.get("GeometryType") == "XY"
    vertices = resolve(geometry.find("DataItem"), workdir)
    assert vertices.ndim == 2 and vertices.shape[1] == 2
    k, polygons = 0, 0
    while k < len(connectivity):  # per cell: 3 (polygon), vertex count, vertex ids
        assert connectivity[k] == 3, (k, connectivity[k])
        count = int(connectivity[k + 1])
        ids = connectivity[k + 2:k + 2 + count]
        assert count >= 3 and len(ids) == count and np.all((ids >= 0) & (ids < len(vertices)))
        assert polygon_area(vertices[ids]) > 0  # counter-clockwise
        k += 2 + count
        polygons += 1
    assert polygons == cells, (polygons, cells)
    check_cell_attributes(grid, workdir, (cells,))
    print("XDMF", os.path.basename(xdmf), ":", resolved, "HDF5 references resolved")


def check_cell_attributes(grid, workdir, shape):
    names = set()
    for attribute in grid.findall("Attribute"):
        assert attribute.get("Center") == "Cell", attribute.attrib
        values = resolve(attribute.find("DataItem"), workdir)
        assert values.shape == shape, (attribute.get("Name"), values.shape, shape)
        assert np.all(np.isfinite(values)), attribute.get("Name")
        names.add(attribute.get("Name"))
    assert {"stress_hydrostatic", "stress_hydrostatic_positive", "area"} <= names, names


if __name__ == "__main__":
    main()
