#!/usr/bin/python3
"""The command line on the fuzz corpus: for every file, `cdem config --check FILE` ends with exit
status 0 (a valid config, printed resolved) or 2 (a clear error on stderr) — never another
status, a signal or a hang. Prints how many were valid and how many errors.

Usage: tests/fuzz/check_corpus.py CDEM CORPUS_DIR"""
import os
import subprocess
import sys

TIMEOUT = 30  # s per file; the loader takes well under one


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    cdem, corpus = sys.argv[1], sys.argv[2]
    files = sorted(os.path.join(corpus, f) for f in os.listdir(corpus))
    files = [f for f in files if os.path.isfile(f)]
    if not files:
        sys.exit(f"check_corpus: no files in {corpus}")
    valid, errors, bad = 0, 0, []
    for path in files:
        try:
            # Material file paths in a config are taken from the config's folder, so the
            # working directory does not matter.
            p = subprocess.run([cdem, "config", "--check", path], capture_output=True,
                               timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            bad.append(f"{path}: no answer after {TIMEOUT} s")
            continue
        stderr = p.stderr.decode(errors="replace")
        if p.returncode == 0:
            valid += 1
        elif p.returncode == 2 and stderr.startswith("error: "):
            errors += 1
        elif p.returncode < 0:
            bad.append(f"{path}: killed by signal {-p.returncode}\n{stderr[-2000:]}")
        elif p.returncode == 2:
            bad.append(f"{path}: exit status 2 without an 'error: ' message\n{stderr[-2000:]}")
        else:
            bad.append(f"{path}: exit status {p.returncode}\n{stderr[-2000:]}")
    print(f"check_corpus: {len(files)} files: {valid} valid, {errors} errors (exit status 2), "
          f"{len(bad)} otherwise")
    for b in bad:
        print("check_corpus: FAIL " + b)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
