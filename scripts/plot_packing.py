#!/usr/bin/python3
"""Draw a `cdem pack` file (HDF5 layout of io/layout.hpp) to a PNG: disks coloured by
coordination (matrix) or drawn grey (fibre), fibre circles outlined, bonds as thin lines when the
packing is small enough to see them."""
import argparse

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("packing", help="HDF5 file written by `cdem pack`")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    parser.add_argument("--bonds", action="store_true", help="draw the bonds")
    args = parser.parse_args()

    with h5py.File(args.packing, "r") as f:
        xy = f["particles/all/position/value"][-1]
        radius = f["particles/all/radius"][()]
        species = f["particles/all/species"][()]
        coordination = f["particles/all/coordination"][()]
        pairs = f["bonds/pairs"][()]
        width, height = f["particles/all/box/edges"][()]
        fibres = f["fibres/circles"][()]
        quality = dict(f["quality"].attrs)

    fig, ax = plt.subplots(figsize=(8, 8 * height / width + 0.6))
    disks = PatchCollection([Circle(c, r) for c, r in zip(xy, radius)], linewidths=0)
    colours = np.where(species == 1, np.nan, coordination)
    disks.set_array(np.ma.masked_invalid(colours))
    disks.set_cmap("viridis")
    disks.set_clim(2, 8)
    ax.add_collection(disks)
    fibre_disks = [Circle(c, r) for c, r, s in zip(xy, radius, species) if s == 1]
    if fibre_disks:
        ax.add_collection(PatchCollection(fibre_disks, facecolor="0.6", linewidths=0))
    for x, y, r in fibres:
        ax.add_patch(Circle((x, y), r, fill=False, edgecolor="red", linewidth=0.8))
    if args.bonds:
        ax.add_collection(LineCollection(xy[pairs], colors="k", linewidths=0.2))
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    ax.set_title(
        f"{int(quality['n_particles'])} disks, compacity {quality['compacity']:.4f}, "
        f"coordination {quality['coordination_mean']:.2f}, fibres {int(quality['n_fibres'])}"
    )
    fig.colorbar(disks, ax=ax, label="bonds per disk (matrix)", shrink=0.8)
    fig.tight_layout()
    fig.savefig(args.output, dpi=130)


if __name__ == "__main__":
    main()
