#!/usr/bin/python3
"""Plot the load-displacement curve and the reactions of a `cdem run` file (HDF5 layout of
io/layout.hpp) to a PNG."""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("run", help="HDF5 file written by `cdem run`")
    parser.add_argument("-o", "--output", required=True, help="PNG to write")
    args = parser.parse_args()

    with h5py.File(args.run, "r") as f:
        curve = {name: f["curve"][name][()] for name in f["curve"]}
        summary = dict(f["summary"].attrs)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ax1.plot(curve["strain"] * 1e6, curve["stress"] / 1e6, "-", color="C0")
    ax1.set_xlabel(r"strain $\varepsilon_{xx}$ [$10^{-6}$]")
    ax1.set_ylabel(r"stress $\sigma_{xx}$ [MPa]")
    ax1.set_title(
        f"E_M = {summary['youngs_modulus'] / 1e9:.4g} GPa, nu_M = {summary['poisson_ratio']:.4g}"
    )
    ax1.grid(alpha=0.3)
    ax2.plot(curve["time"] * 1e3, curve["reaction_right"], label="right (pulled)")
    ax2.plot(curve["time"] * 1e3, -curve["reaction_left"], "--", label="-left (held)")
    ax2.set_xlabel("time [ms]")
    ax2.set_ylabel("x reaction [N]")
    ax2.set_title(f"quasi-static check: max mismatch {100 * summary['reaction_mismatch']:.2f} %")
    ax2.legend()
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.output, dpi=120)


if __name__ == "__main__":
    main()
