#!/usr/bin/python3
"""Writes a LAMMPS data file (atom_style bond) of cdem's square triangular lattice.

The lattice is the one cdem::triangular_lattice builds (core/lattice.cpp): n rows, even rows of n
disks starting at x = R, odd rows of n - 1 disks starting at x = 2R, row pitch sqrt(3) R, with a
bond between every pair of touching disks (what cdem::close_pairs finds on the perfect lattice).
Lengths are in units of the bond length 2R (so R = 1/2): LAMMPS's lj units, mass 1.

Usage: lattice_data.py N OUT  -- N the number of columns and of rows. Prints "disks D bonds B".
Standard library only; written for bench/peers/lammps_ratio.sh.
"""
import math
import sys


def lattice(n):
    r = 0.5
    pitch = math.sqrt(3.0) * r
    ids = []  # ids[row][column] -> atom id (1-based)
    xy = []
    for row in range(n):
        odd = row % 2 == 1
        count = n - 1 if odd else n
        x0 = 2.0 * r if odd else r
        ids.append([])
        for c in range(count):
            xy.append((x0 + 2.0 * r * c, r + pitch * row))
            ids[row].append(len(xy))
    bonds = []
    for row in range(n):
        here = ids[row]
        for c in range(len(here) - 1):
            bonds.append((here[c], here[c + 1]))
        if row + 1 == n:
            continue
        above = ids[row + 1]
        # The disks of the row above at x - R and x + R: for an even row those are columns c - 1
        # and c of the (shorter, shifted) odd row; for an odd row, columns c and c + 1.
        shift = -1 if row % 2 == 0 else 0
        for c in range(len(here)):
            for d in (c + shift, c + shift + 1):
                if 0 <= d < len(above):
                    bonds.append((here[c], above[d]))
    return xy, bonds, r


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    n = int(sys.argv[1])
    xy, bonds, r = lattice(n)
    # Every bond joins touching disks: a check of the index arithmetic above.
    for a, b in bonds:
        (xa, ya), (xb, yb) = xy[a - 1], xy[b - 1]
        assert abs(math.hypot(xb - xa, yb - ya) - 2.0 * r) < 1e-9
    xs = [p[0] for p in xy]
    ys = [p[1] for p in xy]
    with open(sys.argv[2], "w") as f:
        f.write(f"cdem triangular lattice {n}x{n} (bench/peers/lattice_data.py)\n\n")
        f.write(f"{len(xy)} atoms\n{len(bonds)} bonds\n1 atom types\n1 bond types\n\n")
        # Shrink-wrapped x and y (boundary s s p): the box only needs to hold the atoms.
        f.write(f"{min(xs) - r} {max(xs) + r} xlo xhi\n")
        f.write(f"{min(ys) - r} {max(ys) + r} ylo yhi\n")
        f.write("-0.5 0.5 zlo zhi\n\nMasses\n\n1 1.0\n\nAtoms # bond\n\n")
        for k, (x, y) in enumerate(xy, start=1):
            f.write(f"{k} 1 1 {x:.12g} {y:.12g} 0\n")
        f.write("\nBonds\n\n")
        for k, (a, b) in enumerate(bonds, start=1):
            f.write(f"{k} 1 {a} {b}\n")
    print(f"disks {len(xy)} bonds {len(bonds)}")


if __name__ == "__main__":
    main()
