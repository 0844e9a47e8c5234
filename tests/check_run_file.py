#!/usr/bin/python3
"""Opens a `cdem run` output with h5py, as a user's script would, and checks the H5MD skeleton
and cdem's groups (names of io/layout.hpp). Usage: check_run_file.py CDEM_BINARY CONFIG WORKDIR"""
import os
import subprocess
import sys

import h5py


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
        position = f["particles/specimen/position"]
        n = f["particles/specimen/radius"].shape[0]
        assert position["value"].shape == (2, n, 2), position["value"].shape
        assert position["step"].shape == (2,) and position["time"].shape == (2,)
        assert f["particles/specimen/box"].attrs["dimension"][0] == 2
        curve = f["curve"]
        assert curve["stress"].attrs["unit"] == "Pa"
        assert curve["stress"].shape == curve["strain"].shape == curve["step"].shape
        assert f["summary"].attrs["youngs_modulus"] > 0
        assert "[loading]" in f["config"].attrs["toml"]
    print("h5py reads", out, "with", n, "disks: OK")


if __name__ == "__main__":
    main()
