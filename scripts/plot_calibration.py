#!/usr/bin/python3
"""Draw the calibration curves of a `cdem calibrate` HDF5 file (io/layout.hpp) to a PNG:
f(r_mu) = E_M/E_mu and g(r_mu) = nu_M of every packing, their mean with a +-1 std band, the
refinement points, the target nu and the calibrated r_mu (MODEL.md §5)."""
import argparse
import tomllib

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("curves", help="HDF5 file written by `cdem calibrate` (--curves)")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    args = parser.parse_args()

    with h5py.File(args.curves, "r") as f:
        config = tomllib.loads(f["config"].attrs["toml"].decode()
                               if isinstance(f["config"].attrs["toml"], bytes)
                               else f["config"].attrs["toml"])
        sweep, refine = f["curves/sweep"], f["curves/refinement"]
        r = sweep["radius_ratio"][()]
        fk, gk = sweep["modulus_ratio"][()], sweep["poisson_ratio"][()]
        rr = refine["radius_ratio"][()]
        gr = refine["poisson_ratio"][()] if rr.size else np.empty((0, fk.shape[1]))
        result = dict(f["result"].attrs)

    target_nu = config["calibration"]["poisson_ratio"]
    chosen = result["beam_radius_ratio"]
    fig, (ax_f, ax_g) = plt.subplots(1, 2, figsize=(10, 4))
    for ax, values, label in ((ax_f, fk, r"$f = E_M/E_\mu$"), (ax_g, gk, r"$g = \nu_M$")):
        for k in range(values.shape[1]):
            ax.plot(r, values[:, k], color="0.7", lw=0.8)
        mean, std = values.mean(axis=1), values.std(axis=1, ddof=1) if values.shape[1] > 1 else 0
        ax.fill_between(r, mean - std, mean + std, color="C0", alpha=0.25, label=r"mean $\pm$ 1 std")
        ax.plot(r, mean, color="C0", lw=1.5, label=f"mean of {values.shape[1]} packings")
        ax.axvline(chosen, color="C3", lw=1, ls="--", label=rf"calibrated $\tilde r_\mu$ = {chosen:.4f}")
        ax.set_xlabel(r"beam radius ratio $\tilde r_\mu$")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    ax_g.axhline(target_nu, color="C2", lw=1, label=rf"target $\nu$ = {target_nu}")
    if rr.size:
        ax_g.plot(rr, gr.mean(axis=1), "o", color="C3", ms=4, label="refinement")
    ax_f.set_yscale("log")
    ax_g.legend(fontsize=8)
    ax_f.legend(fontsize=8, loc="upper left")
    e = result["youngs_modulus_mean"], result["youngs_modulus_std"]
    n = result["poisson_ratio_mean"], result["poisson_ratio_std"]
    fig.suptitle(rf"E_M = {e[0] / 1e9:.1f} $\pm$ {e[1] / 1e9:.1f} GPa, "
                 rf"$\nu_M$ = {n[0]:.4f} $\pm$ {n[1]:.4f} over the calibration packings",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)


if __name__ == "__main__":
    main()
