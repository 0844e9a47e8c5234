#!/usr/bin/python3
"""Checks of the study runner through the command line (ctest runs each part): results are
the same, in every record and dataset but timing and host provenance, whatever the thread
count, shard split, MPI rank count or interruption history (20 seeded kills while running,
writing a record and collecting); a damaged record is set aside, and collect merges the others
and names it with what is wrong; bad study folders are refused; output that cannot be written
stops the study cleanly and it resumes; a failing realisation is recorded; a realisation re-runs
alone bit for bit; another study's folder is refused; a cell with loading.solver =
"quasi-static" runs through cdem study and cdem stats beside the explicit one; a precision study
stops each cell where its targets say, with the same results on any thread count, over MPI and
through kills; a cross-check's companion cells run their parents' realisations; a sweep is the
study of its variants written out.

Usage: tests/check_study.py CDEM STUDY.toml WORK_DIR PART [--seed S] [--kills K]
PART: threads | shards | resume | mpi | failure | rerun | refuse | layout | diskfull | kills |
      damaged | quasi_static (STUDY.toml: tests/data/study_tiny.toml); precision
      (tests/data/study_precision.toml); cross_check (tests/data/study_cross_check.toml)

Two runs are compared dataset by dataset and attribute by attribute (the bytes of each array):
every record file of the study folder and study.h5, leaving out only /provenance, the
run_time and host columns of the tables and /study_record/timing of the records."""
import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import h5py
import numpy as np

# What two runs of a study may differ in: timing and host provenance (io/layout.hpp).
SKIPPED_GROUPS = {"/provenance", "/study_record/timing"}
SKIPPED_NAMES = {"run_time", "host"}


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def run(cmd, expect=0, env=None, **kw):
    print("$", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, **kw)
    if expect is not None and p.returncode != expect:
        print(p.stdout)
        print(p.stderr)
        fail(f"exit status {p.returncode}, expected {expect}: {' '.join(cmd)}")
    return p


def same_value(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        if a.dtype.kind in "OSU" or b.dtype.kind in "OSU":
            return a.shape == b.shape and [str(x) for x in a.ravel()] == [str(x) for x in b.ravel()]
        return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return True
    return a == b


def compare_h5(path_a, path_b):
    """Every dataset and attribute of a equals b's, but the skipped ones; the same names."""
    with h5py.File(path_a, "r") as fa, h5py.File(path_b, "r") as fb:
        names_a, names_b = [], []
        fa.visit(names_a.append)
        fb.visit(names_b.append)
        kept = lambda n: not any(("/" + n).startswith(g) for g in SKIPPED_GROUPS)
        names_a = sorted(n for n in names_a if kept(n))
        names_b = sorted(n for n in names_b if kept(n))
        if names_a != names_b:
            fail(f"{path_a} and {path_b} hold different objects: "
                 f"{sorted(set(names_a) ^ set(names_b))[:10]}")
        for n in [""] + names_a:
            oa, ob = (fa[n], fb[n]) if n else (fa, fb)
            if sorted(oa.attrs) != sorted(ob.attrs):
                fail(f"{path_a}:{n}: attributes differ: {sorted(oa.attrs)} / {sorted(ob.attrs)}")
            for k in oa.attrs:
                if not same_value(oa.attrs[k], ob.attrs[k]):
                    fail(f"{path_a}:{n} attribute {k}: {oa.attrs[k]!r} != {ob.attrs[k]!r}")
            if isinstance(oa, h5py.Dataset) and n.rsplit("/", 1)[-1] not in SKIPPED_NAMES:
                if not same_value(oa[()], ob[()]):
                    fail(f"{path_a}:{n}: the data differ from {path_b}")


def records_of(folder):
    out = []
    for root, _, files in os.walk(os.path.join(folder, "records")):
        for f in files:
            out.append(os.path.relpath(os.path.join(root, f), folder))
    return sorted(out)


def compare_studies(a, b):
    ra, rb = records_of(a), records_of(b)
    ra = [r for r in ra if not r.endswith(".corrupt")]
    rb = [r for r in rb if not r.endswith(".corrupt")]
    if ra != rb:
        fail(f"{a} and {b} hold different record files: {sorted(set(ra) ^ set(rb))}")
    for r in ra:
        if r.endswith(".partial"):
            fail(f"{b}: a temporary file is left: {r}")
        if r.endswith(".h5"):
            compare_h5(os.path.join(a, r), os.path.join(b, r))
        elif open(os.path.join(a, r), "rb").read() != open(os.path.join(b, r), "rb").read():
            fail(f"{r} differs between {a} and {b}")
    compare_h5(os.path.join(a, "study.h5"), os.path.join(b, "study.h5"))
    print(f"same results: {a} and {b} ({len(ra)} record files and study.h5)")


def study(cdem, toml, out, *extra, expect=0, env=None):
    return run([cdem, "study", toml, "-o", out, "--quiet", *extra], expect=expect, env=env)


def study_copy(args, name, replacements):
    """A copy of the study file in the work folder (its case config path made absolute)."""
    text = open(args.study).read()
    configs = os.path.abspath(os.path.join(os.path.dirname(args.study), "../../configs"))
    text = text.replace('config = "../../configs/', f'config = "{configs}/')
    for old, new in replacements:
        if old not in text:
            fail(f"{args.study} has no '{old}' to change")
        text = text.replace(old, new)
    path = os.path.join(args.work, name)
    open(path, "w").write(text)
    return path


def reference(args):
    ref = os.path.join(args.work, "reference")
    study(args.cdem, args.study, ref, "--threads", "2")
    return ref


def part_threads(args):
    ref = reference(args)
    one = os.path.join(args.work, "one_thread")
    study(args.cdem, args.study, one, "--threads", "1")
    compare_studies(ref, one)


def part_shards(args):
    ref = reference(args)
    out = os.path.join(args.work, "shards")
    # The shards side by side, as a job array would run them, then the merge.
    procs = [subprocess.Popen([args.cdem, "study", args.study, "-o", out, "--quiet",
                               "--threads", "1", "--shard", f"{k}/3"]) for k in range(1)]
    for p in procs:
        if p.wait() != 0:
            fail("shard 0/3 failed")
    procs = [subprocess.Popen([args.cdem, "study", args.study, "-o", out, "--quiet",
                               "--threads", "1", "--shard", f"{k}/3"]) for k in (1, 2)]
    for p in procs:
        if p.wait() != 0:
            fail("a shard failed")
    if os.path.exists(os.path.join(out, "study.h5")):
        fail("a shard merged: only collect should")
    run([args.cdem, "collect", out])
    compare_studies(ref, out)
    run([args.cdem, "study", args.study, "-o", out, "--shard", "3/3"], expect=2)


def part_resume(args):
    """A record damaged after the fact (truncated) is set aside as .corrupt and re-run, never
    merged; the resumed study equals the straight one. (Kills and resumes: part kills.)"""
    ref = reference(args)
    out = os.path.join(args.work, "damaged")
    shutil.copytree(ref, out)
    victim = os.path.join(out, [r for r in records_of(out) if r.endswith("r000001.h5")][0])
    with open(victim, "r+b") as f:
        f.truncate(os.path.getsize(victim) // 2)
    study(args.cdem, args.study, out, "--threads", "2", "--resume")
    if not os.path.exists(victim + ".corrupt"):
        fail("the truncated record was not set aside")
    compare_studies(ref, out)
    print("resume: the truncated record set aside and re-run, results equal to the straight run")


def mpi_env():
    env = dict(os.environ)
    # OpenMPI refuses root unless told; CI runs as root in a container.
    env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
                "OMPI_MCA_rmaps_base_oversubscribe": "1"})
    # OpenMPI does not free what MPI_Init allocates: LeakSanitizer (a sanitizer build) would
    # report it as ours.
    env["ASAN_OPTIONS"] = env.get("ASAN_OPTIONS", "") + ":detect_leaks=0"
    return env


def part_mpi(args):
    if shutil.which("mpirun") is None:
        fail("mpirun not found: scripts/setup-debian.sh installs openmpi-bin")
    ref = reference(args)
    for ranks in (1, 3):
        out = os.path.join(args.work, f"mpi{ranks}")
        run(["mpirun", "--oversubscribe", "-n", str(ranks), args.cdem, "study", args.study,
             "-o", out, "--quiet"], env=mpi_env())
        compare_studies(ref, out)


def part_failure(args):
    ref = reference(args)
    with h5py.File(os.path.join(ref, "study.h5"), "r") as f:
        t = f["cells/single_fibre/impossible/realisations"]
        status = [s.decode() for s in t["status"][()]]
        message = [s.decode() for s in t["message"][()]]
        if status != ["error"] * len(status):
            fail(f"the impossible variant's realisations: status {status}, expected error")
        if not all("random sequential addition placed" in m for m in message):
            fail(f"their messages do not say why: {message}")
        strong = [s.decode() for s in f["cells/single_fibre/strong/realisations/status"][()]]
        if any(s not in ("failed", "max_strain") for s in strong):
            fail(f"the strong variant did not run to its end: {strong}")
    print(f"the failing realisations are recorded ({message[0][:70]}...), the study completed")


def part_rerun(args):
    ref = reference(args)
    out = os.path.join(args.work, "rerun.h5")
    run([args.cdem, "run", "--from-study", ref, "--realisation", "2", "--case", "single_fibre",
         "--variant", "strong", "-o", out, "--quiet"])
    record = os.path.join(ref, "records/single_fibre/strong/r000002.h5")
    # The same file but the stamp: compare everything the run wrote.
    global SKIPPED_GROUPS
    saved = SKIPPED_GROUPS
    SKIPPED_GROUPS = SKIPPED_GROUPS | {"/study_record"}
    compare_h5(record, out)
    SKIPPED_GROUPS = saved
    print("realisation 2 re-run alone equals its record")
    run([args.cdem, "run", "--from-study", ref, "--realisation", "9", "--case", "single_fibre",
         "--variant", "strong", "-o", out], expect=2)
    p = run([args.cdem, "run", "--from-study", ref, "--realisation", "0", "-o", out], expect=2)
    if "several cells" not in p.stderr:
        fail(f"an ambiguous cell: unclear message: {p.stderr}")


def part_refuse(args):
    ref = reference(args)
    other = study_copy(args, "other.toml", [("seed = 7", "seed = 8")])
    p = study(args.cdem, other, ref, expect=2)
    if "--force" not in p.stderr or "tiny" not in p.stderr:
        fail(f"refusal without a clear message: {p.stderr}")
    print("another study's folder refused:", p.stderr.strip())


def part_quasi_static(args):
    """A cell with loading.solver = "quasi-static" through cdem study and cdem stats: the tiny
    study with its impossible variant swapped for the quasi-static solver, beside the explicit
    one, on the same realisations (a few seconds)."""
    text = open(args.study).read()
    at = text.index('[[variant]]\nname = "impossible"')
    toml = study_copy(args, "quasi_static.toml", [(text[at:], '[[variant]]\nname = "quasi_static"\n'
                                                  'set = ["loading.solver=quasi-static"]\n')])
    out = os.path.join(args.work, "quasi_static")
    study(args.cdem, toml, out, "--threads", "2")
    with h5py.File(os.path.join(out, "study.h5"), "r") as f:
        cells = {}
        for variant in ("strong", "quasi_static"):
            t = f[f"cells/single_fibre/{variant}/realisations"]
            status = [s.decode() for s in t["status"][()]]
            if any(s not in ("failed", "max_strain") for s in status):
                fail(f"the {variant} cell did not run to its end: {status}")
            cells[variant] = t
        seeds = [c["packing_seed"][()].tolist() for c in cells.values()]
        if seeds[0] != seeds[1]:
            fail(f"the two cells' realisations differ: packing seeds {seeds}")
        q = cells["quasi_static"]["initiation_load"][()]
        e = cells["strong"]["initiation_load"][()]
        peak = cells["quasi_static"]["peak_load"][()]
        if not np.all(np.isfinite(q)) or np.any(q <= 0.0) or np.any(q > peak * (1 + 1e-12)):
            fail(f"quasi-static initiation loads {q} (peaks {peak})")
    stats = json.loads(run([args.cdem, "stats", out, "--json"]).stdout)
    variants = sorted(c["variant"] for c in stats["cases"])
    if variants != ["quasi_static", "strong"]:
        fail(f"cdem stats gives cells {variants}")
    for c in stats["cases"]:
        if c["n"] != len(q):
            fail(f"cdem stats counts {c['n']} realisations of {c['variant']}, expected {len(q)}")
    print(f"quasi-static cell through study and stats: initiation {q} against explicit {e}")


def part_layout(args):
    ref = reference(args)
    path = os.path.join(ref, "study.h5")
    run(["h5dump", "-H", path])
    with h5py.File(path, "r") as f:
        if f.attrs["cdem_schema"] != "cdem.study":
            fail("schema attribute")
        for key in ("cdem_version", "git_commit", "compiler", "build_flags", "hdf5_version",
                    "boost_version", "study_definition", "study_hash", "study_seed", "started",
                    "collected"):
            if key not in f["provenance"].attrs:
                fail(f"provenance lacks {key}")
        cell = f["cells/single_fibre/strong"]
        t = cell["realisations"]
        columns = [c for c in t.attrs["columns"]]
        n = cell.attrs["realisations"]
        for c in columns:
            if t[c].shape != (n,):
                fail(f"column {c}: shape {t[c].shape}, expected ({n},)")
        for c in ("realisation", "packing_seed", "fibre_seed", "status", "run_time", "peak_load",
                  "first_mechanism", "main_crack_angle", "initiation_load"):
            if c not in columns:
                fail(f"the table lacks {c}")
        if len(set(t["packing_seed"][()])) != n:
            fail("realisations share a packing seed")
        for g in ("curves", "events", "main_crack_path", "failed_disks"):
            off = cell[g]["offsets"][()]
            if off.shape != (n + 1,) or off[0] != 0 or np.any(np.diff(off) < 0):
                fail(f"{g}/offsets malformed: {off}")
            for name, d in cell[g].items():
                if name != "offsets" and d.shape[0] != off[-1]:
                    fail(f"{g}/{name}: {d.shape[0]} rows, offsets say {off[-1]}")
        curve = cell["curves"]
        off = curve["offsets"][()]
        peak = np.array([curve["load"][off[r]:off[r + 1]].max() for r in range(n)])
        # The peak is tracked every step, the curve sampled every record_every steps.
        table_peak = t["peak_load"][()]
        if np.any(peak > table_peak * (1 + 1e-12)) or np.any(peak < 0.9 * table_peak):
            fail(f"the curves' maxima {peak} do not match the table's peak loads {table_peak}")
    print(f"study.h5 layout: {len(columns)} columns, ragged curves, events, paths, failed disks")


def wait_for(predicate, timeout, what):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.01)
    fail(f"no {what} after {timeout} s")


def partials(folder):
    out = [r for r in records_of(folder) if r.endswith(".partial")]
    if os.path.exists(os.path.join(folder, "study.h5.partial")):
        out.append("study.h5.partial")
    return out


def valid_records(folder):
    return [r for r in records_of(folder) if r.endswith(".h5")]


def check_nothing_lost(folder, before, label):
    lost = sorted(set(before) - set(valid_records(folder)))
    if lost:
        fail(f"{label}: records lost: {lost}")


def kills_while_running(cmd, out, rng, straight, count, moments=(0.05, 0.5)):
    """`count` SIGKILLs of `cmd` (a study into `out`) at seeded random moments, a fraction
    `moments` of the straight run's time `straight` after each start; each run resumes the last.
    A run that ends before its kill is let be (a finished folder is removed to start over, the
    kills need work to interrupt). Every record on disk before a kill must be there after it."""
    kills = attempts = 0
    while kills < count:
        attempts += 1
        if attempts > 10 * max(count, 20):
            fail("too many runs ended before their kill")
        if os.path.exists(os.path.join(out, "study.h5")):
            shutil.rmtree(out)
        before = valid_records(out) if os.path.exists(out) else []
        p = subprocess.Popen(cmd)
        try:
            p.wait(timeout=rng.uniform(*moments) * straight)
            if p.returncode != 0:
                fail(f"a resumed run failed with status {p.returncode}")
            continue
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGKILL)
            p.wait()
        kills += 1
        check_nothing_lost(out, before, f"run-phase kill {kills}")
        print(f"  run kill {kills}: {len(valid_records(out))} records", flush=True)


def part_kills(args):
    """Seeded kills (SIGKILL) in the three phases of a study, --kills of them in all (at least
    20 by default from ctest): while realisations run (at random moments), while a record is
    being written, and while `cdem collect` writes study.h5 (CDEM_FAULT_WRITE_PAUSE holds each
    atomic write half done, so the kill lands inside it). After each: no record is lost (every
    record on disk before the kill is still there and valid), study.h5 is the old one or none;
    at the end the results equal the uninterrupted run's."""
    args.study = study_copy(args, "longer.toml", [("realisations = 4", "realisations = 8")])
    # The work folder is new (main), so the reference runs whole: its time is the straight run's.
    start = time.monotonic()
    ref = reference(args)
    straight = time.monotonic() - start
    out = os.path.join(args.work, "killed")
    rng = random.Random(args.seed)
    total = max(args.kills, 20)
    in_write = max(4, total // 5)
    in_collect = max(4, total // 5)
    in_run = total - in_write - in_collect
    print(f"kills: seed {args.seed} (--seed to repeat): {in_run} while running, {in_write} "
          f"while writing a record, {in_collect} while collecting", flush=True)
    cmd = [args.cdem, "study", args.study, "-o", out, "--quiet", "--threads", "2"]
    paused = dict(os.environ, CDEM_FAULT_WRITE_PAUSE="0.5")

    kills = {"run": in_run, "write": 0, "collect": 0}
    # 1. at random moments while realisations run
    kills_while_running(cmd, out, rng, straight, in_run)
    # 2. inside a record's write: killed while its temporary is half written
    while kills["write"] < in_write:
        if os.path.exists(os.path.join(out, "study.h5")):
            shutil.rmtree(out)
        before = valid_records(out) if os.path.exists(out) else []
        p = subprocess.Popen(cmd, env=paused)
        # inside the k-th write of this run (k seeded), so the kills hit different records
        target, seen = rng.randint(1, 4), set()

        def writing():
            seen.update(r for r in partials(out) if r.endswith(".h5.partial"))
            return len(seen) >= target or p.poll() is not None

        wait_for(writing, 120, "record being written")
        if p.poll() is not None:
            continue
        time.sleep(rng.uniform(0.0, 0.4))
        p.send_signal(signal.SIGKILL)
        p.wait()
        kills["write"] += 1
        check_nothing_lost(out, before, f"write-phase kill {kills['write']}")
        print(f"  write kill {kills['write']}: {partials(out)} left half written, "
              f"{len(valid_records(out))} records", flush=True)
    # every realisation recorded, then kills inside collect's write of study.h5
    p = subprocess.run([args.cdem, "study", args.study, "-o", out, "--quiet", "--threads", "2"])
    if p.returncode != 0:
        fail(f"the resume after the write kills failed with status {p.returncode}")
    study_h5 = os.path.join(out, "study.h5")
    while kills["collect"] < in_collect:
        if kills["collect"] % 2 == 1:
            os.remove(study_h5)  # a first collect as well as a repeated one
        existed = os.path.exists(study_h5)
        whole = open(study_h5, "rb").read() if existed else b""  # (provenance has its time)
        p = subprocess.Popen([args.cdem, "collect", out], env=paused,
                             stdout=subprocess.DEVNULL)
        wait_for(lambda: os.path.exists(study_h5 + ".partial") or p.poll() is not None, 60,
                 "study.h5 being written")
        if p.poll() is not None:
            fail("collect ended before its kill (the pause did not hold it)")
        time.sleep(rng.uniform(0.0, 0.4))
        p.send_signal(signal.SIGKILL)
        p.wait()
        kills["collect"] += 1
        if existed and open(study_h5, "rb").read() != whole:
            fail("a killed collect changed study.h5")
        if not existed and os.path.exists(study_h5):
            fail("a killed collect left a study.h5")
        print(f"  collect kill {kills['collect']}: study.h5 "
              f"{'unchanged' if existed else 'still absent'}", flush=True)
        run([args.cdem, "collect", out])
    compare_studies(ref, out)
    print(f"kills: {sum(kills.values())} survived ({kills}), results equal to the straight run")


def part_diskfull(args):
    """Output that cannot be written (a file-size limit, as a full disk): the study stops with a
    clear error naming the file, exit status 1; no temporary is left, every record present is
    valid; once the limit is lifted the same command completes it, with the results of an
    uninterrupted run."""
    import resource
    ref = reference(args)
    out = os.path.join(args.work, "limited")
    sizes = [os.path.getsize(os.path.join(ref, r)) for r in records_of(ref) if r.endswith(".h5")]
    # (a file-size limit is per file) room for the records of the failing realisations, not for
    # those of the runs
    limit = (min(sizes) + max(sizes)) // 2

    def limited():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    cmd = [args.cdem, "study", args.study, "-o", out, "--quiet", "--threads", "1"]
    print("$", " ".join(cmd), f"(file size limit {limit} bytes)", flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=limited)
    print(p.stderr.strip())
    if p.returncode != 1:
        fail(f"exit status {p.returncode} with the output limited, expected 1")
    if "error:" not in p.stderr or out not in p.stderr:
        fail(f"the error does not name the file it could not write: {p.stderr}")
    left = [r for r in records_of(out) if r.endswith(".partial")]
    if left or os.path.exists(os.path.join(out, "study.h5.partial")):
        fail(f"temporaries left after the failed write: {left}")
    # whatever records are there are whole (the next run keeps them)
    kept = [r for r in records_of(out) if r.endswith(".h5")]
    print(f"{len(kept)} records written before the limit")
    p = run([args.cdem, "study", args.study, "-o", out, "--threads", "1"])
    if f"{len(kept)} already recorded" not in p.stdout:
        fail(f"the resumed run did not keep the {len(kept)} records: {p.stdout}")
    compare_studies(ref, out)
    # collect under the limit: study.h5 is refused whole, the old one stays readable
    before = open(os.path.join(out, "study.h5"), "rb").read()
    cmd = [args.cdem, "collect", out]
    p = subprocess.run(cmd, capture_output=True, text=True,
                       preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096)))
    print(p.stderr.strip())
    if p.returncode == 0:
        fail("collect succeeded under a 4 kB file size limit")
    if open(os.path.join(out, "study.h5"), "rb").read() != before:
        fail("a failed collect changed study.h5")
    if os.path.exists(os.path.join(out, "study.h5.partial")):
        fail("a failed collect left study.h5.partial")


def file_digest(path):
    return open(path, "rb").read()


def expect_message(p, words, what):
    message = p.stderr.strip()
    for w in words:
        if w not in message:
            fail(f"{what}: the message does not say '{w}':\n{message}")


def part_damaged(args):
    """Records damaged after the fact, five ways: (a) truncated, (b) bytes of its frame
    positions overwritten (the checksum fails), (c) not HDF5, (d) another schema version, (e)
    empty; a
    damaged study.h5 (truncated, then garbage). `cdem collect`: exit status 2, each record named
    on stderr with what is wrong, study.h5 rebuilt with exactly the valid records (the damaged
    ones "missing"), nothing deleted or changed; `cdem study` then sets exactly those five aside
    as .corrupt (their bytes kept) and runs them again, with results equal to the untouched
    run. Then `cdem run --from-study` and `cdem collect` on bad folders: exit status 2 and the
    file named; a damaged study.h5 does not stop --from-study (it reads study.toml only)."""
    ref = reference(args)
    out = os.path.join(args.work, "damaged")
    shutil.copytree(ref, out)
    rec = lambda variant, r: os.path.join(out, f"records/single_fibre/{variant}/r00000{r}.h5")
    truncated, checksum, not_hdf5, version = (rec("strong", 0), rec("strong", 1),
                                              rec("impossible", 2), rec("strong", 3))
    with open(truncated, "r+b") as f:
        f.truncate(os.path.getsize(truncated) * 2 // 3)
    frames = "/particles/all/position/value"
    with h5py.File(checksum, "r") as f:
        d = f[frames]
        offset = d.id.get_offset()  # None: chunked (one checksummed chunk)
        if offset is None:
            info = d.id.get_chunk_info(0)
            offset, size = info.byte_offset, info.size
        else:
            size = d.id.get_storage_size()
    with open(checksum, "r+b") as f:
        f.seek(offset + size // 2)
        chunk = f.read(16)
        f.seek(offset + size // 2)
        f.write(bytes(b ^ 0xFF for b in chunk))
    with open(not_hdf5, "w") as f:
        f.write("a copy gone wrong: not HDF5 at all\n")
    with h5py.File(version, "r+") as f:
        f.attrs["cdem_schema_version"] = np.int64(7)
    empty = rec("impossible", 0)
    open(empty, "wb").close()
    damaged = {truncated: ["truncated: "], checksum: [frames, "unreadable", "Fletcher32"],
               not_hdf5: ["not an HDF5 file"], version: ["schema version 7, expected 1"],
               empty: ["empty (0 bytes)"]}
    files_before = {r: file_digest(os.path.join(out, r)) for r in records_of(out)}
    study_h5 = os.path.join(out, "study.h5")
    whole = file_digest(study_h5)
    for label, bad in (("truncated", whole[: len(whole) // 2]), ("garbage", b"\x89HDF garbage" * 9)):
        open(study_h5, "wb").write(bad)
        p = run([args.cdem, "collect", out], expect=2)
        print(p.stderr.strip())
        expect_message(p, [study_h5, "replaced"], f"collect over a {label} study.h5")
        lines = p.stderr.strip().splitlines()
        for path, words in damaged.items():
            line = [x for x in lines if path in x]
            if len(line) != 1:
                fail(f"collect: {path} is not named once on stderr:\n{p.stderr}")
            for w in words:
                if w not in line[0]:
                    fail(f"collect: the line for {path} does not say '{w}': {line[0]}")
        expect_message(p, ["5 records damaged", f"cdem study STUDY.toml -o {out}"], "collect")
        if "collected 3 of 8 realisations" not in p.stdout:
            fail(f"collect did not merge the 3 valid records: {p.stdout}")
        after = {r: file_digest(os.path.join(out, r)) for r in records_of(out)}
        if after != files_before:
            fail("collect changed, added or removed record files: "
                 f"{sorted(set(after) ^ set(files_before))}")
    # study.h5 holds exactly the valid records: the damaged rows "missing" and empty, the others
    # those of the untouched run
    with h5py.File(study_h5, "r") as f, h5py.File(os.path.join(ref, "study.h5"), "r") as g:
        for variant in ("strong", "impossible"):
            a = f[f"cells/single_fibre/{variant}"]
            b = g[f"cells/single_fibre/{variant}"]
            status = [x.decode() for x in a["realisations/status"][()]]
            message = [x.decode() for x in a["realisations/message"][()]]
            expected = [x.decode() for x in b["realisations/status"][()]]
            oa, ob = a["curves/offsets"][()], b["curves/offsets"][()]
            for r in range(4):
                if rec(variant, r) in damaged:
                    if status[r] != "missing" or not message[r] or oa[r + 1] != oa[r]:
                        fail(f"{variant} r{r} (damaged): status {status[r]} '{message[r]}', "
                             f"{oa[r + 1] - oa[r]} curve rows in study.h5")
                    continue
                if status[r] != expected[r]:
                    fail(f"{variant} r{r}: status {status[r]}, the untouched run's {expected[r]}")
                for name in b["curves"]:
                    if name != "offsets" and not same_value(
                            a["curves"][name][oa[r]:oa[r + 1]], b["curves"][name][ob[r]:ob[r + 1]]):
                        fail(f"{variant} r{r}: curve column {name} differs from the untouched run")
    print("collect: the 5 damaged records named with their reasons, the 3 valid ones merged, "
          "nothing deleted, study.h5 rebuilt")
    p = study(args.cdem, args.study, out, "--threads", "2")
    if "3 already recorded, 5 run now" not in p.stdout:
        fail(f"the resumed study did not run exactly the 5 damaged records again: {p.stdout}")
    for path in damaged:
        if file_digest(path + ".corrupt") != files_before[os.path.relpath(path, out)]:
            fail(f"{path}: not set aside with its damaged bytes as .corrupt")
        expect_message(p, [path, "set aside as " + path + ".corrupt"], "study (resume)")
    compare_studies(ref, out)
    print("resume: exactly the 5 damaged records set aside (bytes kept) and run again, results "
          "equal to the untouched run")

    # bad study folders
    bad = os.path.join(args.work, "bad")
    os.makedirs(bad)
    toml = os.path.join(bad, "study.toml")
    definition = file_digest(os.path.join(ref, "study.toml"))

    def refused(words, label):
        for cmd in ([args.cdem, "run", "--from-study", bad, "--realisation", "0", "--case",
                     "single_fibre", "--variant", "strong", "-o",
                     os.path.join(args.work, "rerun.h5"), "--quiet"],
                    [args.cdem, "collect", bad]):
            p = run(cmd, expect=2)
            print("   ", p.stderr.strip())
            expect_message(p, words, f"{cmd[1]} of {label}")
            if os.path.exists(os.path.join(bad, "study.h5")) and cmd[1] == "collect":
                fail(f"collect of {label} wrote a study.h5")

    shutil.rmtree(bad)
    refused([bad], "a missing folder")
    os.makedirs(bad)
    refused([bad, "not a study folder", "study.toml"], "a folder that is not a study")
    open(toml, "wb").write(b"\x00\x13\xfe garbage \x00" * 40)
    refused([toml, "not a text file"], "a garbage study.toml")
    open(toml, "wb").write(b"")
    refused([toml, "empty"], "an empty study.toml")
    for cut in (len(definition) // 2, len(definition) - 30):
        open(toml, "wb").write(definition[:cut])
        refused([toml], f"study.toml cut at {cut} of {len(definition)} bytes")
    # cut where it still parses (the last cell dropped), and a line added: not what cdem wrote
    open(toml, "wb").write(definition[:definition.rindex(b"\n[[cell]]") + 1])
    refused([toml, "not the definition `cdem study` wrote"], "study.toml without its last cell")
    open(toml, "wb").write(definition + b"# a note\n")
    refused([toml, "not the definition `cdem study` wrote"], "a study.toml with a line added")
    shutil.copy(args.study, toml)
    refused([toml, "not a study folder's definition"], "a study file as study.toml")
    # study.h5 is not read by --from-study: damaged, it runs all the same
    open(toml, "wb").write(definition)
    outside = os.path.join(args.work, "rerun.h5")
    for label, content in (("garbage", b"garbage"), ("truncated", whole[: len(whole) // 3])):
        open(os.path.join(bad, "study.h5"), "wb").write(content)
        p = run([args.cdem, "run", "--from-study", bad, "--realisation", "9", "--case",
                 "single_fibre", "--variant", "strong", "-o", outside], expect=2)
        expect_message(p, ["--realisation 9"], f"--from-study with a {label} study.h5")
    shutil.copy(os.path.join(ref, "study.h5"), os.path.join(bad, "study.h5"))
    with h5py.File(os.path.join(bad, "study.h5"), "r+") as f:
        f.attrs["cdem_schema_version"] = np.int64(99)
    run([args.cdem, "run", "--from-study", bad, "--realisation", "0", "--case", "single_fibre",
         "--variant", "strong", "-o", outside, "--quiet"])
    print("bad folders: exit status 2 and the file named; --from-study reads no study.h5")


RAN = ("failed", "max_strain")


def precision_at(table, k, target):
    """Each quantity's (half-width, target half-width, reached) over realisations 0..k-1 that ran,
    by SciPy: the mean's t-interval, or Wilson's interval of a proportion."""
    from scipy import stats
    status = [x.decode() for x in table["status"][()][:k]]
    ran = [i for i in range(k) if status[i] in RAN]
    out = []
    for q in target["quantities"]:
        if "=" in q:
            column, value = q.split("=", 1)
            texts = [table[column][()][i].decode() for i in ran]
            ci = stats.binomtest(texts.count(value), len(texts)).proportion_ci(
                confidence_level=target["level"], method="wilson")
            half, aim = (ci.high - ci.low) / 2, target["proportion_half_width"]
        else:
            x = table[q][()][ran]
            x = x[~np.isnan(x)]
            mean = x.mean()
            half = (stats.t.ppf(0.5 + target["level"] / 2, len(x) - 1) * x.std(ddof=1)
                    / np.sqrt(len(x)))
            aim = target["relative_half_width"] * abs(mean)
        out.append((half, aim, half <= aim))
    return out


def check_precision(folder, target, first, cap, step):
    """Every cell stopped where its precision says: at each earlier round boundary some target
    was not met, at its count every target is met or the cap reached; its attributes say so.
    Returns {cell: (count, stopped)}."""
    outcome = {}
    with h5py.File(os.path.join(folder, "study.h5"), "r") as f:
        for case in f["cells"]:
            for variant in f["cells"][case]:
                cell = f["cells"][case][variant]
                n = int(cell.attrs["realisations"])
                t = cell["realisations"]
                boundaries = list(range(first, cap, step)) + [cap]
                if n not in boundaries:
                    fail(f"{case}/{variant}: {n} realisations, not a round boundary {boundaries}")
                for k in boundaries[:boundaries.index(n)]:
                    if all(r for _, _, r in precision_at(t, k, target)):
                        fail(f"{case}/{variant}: every target met at {k}, yet it ran {n}")
                at_n = precision_at(t, n, target)
                reached = all(r for _, _, r in at_n)
                stopped = cell.attrs["precision_stopped"]
                expected = "targets_reached" if reached else "max_realisations"
                if not reached and n != cap:
                    fail(f"{case}/{variant}: stopped at {n}, targets not met, below the cap {cap}")
                if stopped != expected:
                    fail(f"{case}/{variant}: precision_stopped {stopped}, expected {expected}")
                if list(cell.attrs["precision_reached"]) != [int(r) for _, _, r in at_n]:
                    fail(f"{case}/{variant}: precision_reached {cell.attrs['precision_reached']}")
                if cell.attrs["precision_rounds"] != boundaries.index(n) + 1:
                    fail(f"{case}/{variant}: precision_rounds {cell.attrs['precision_rounds']}")
                half = [h for h, _, _ in at_n]
                if not np.allclose(cell.attrs["precision_half_width"], half, rtol=1e-9, atol=0):
                    fail(f"{case}/{variant}: half-widths {cell.attrs['precision_half_width']}, "
                         f"SciPy's {half}")
                outcome[f"{case}/{variant}"] = (n, stopped)
                print(f"  {case}/{variant}: {n} realisations, {stopped}, half-widths {half} "
                      f"against {[a for _, a, _ in at_n]}")
    return outcome


def part_precision(args):
    """A precision study (tests/data/study_precision.toml): each cell stops where its targets
    say (SciPy's intervals at every round boundary), the rounds happen (a cell runs to the cap, one
    stops after the first round); the same records and study.h5 with 1 and 2 threads, run again,
    killed and resumed (seeded kills while the rounds run) and over 3 MPI ranks; --shard refused;
    collect, stats and run --from-study cope with cells of different counts."""
    import tomllib
    target = tomllib.load(open(args.study, "rb"))["study"]["precision"]
    first = tomllib.load(open(args.study, "rb"))["study"]["realisations"]
    cap, step = target["max_realisations"], target["round"]
    start = time.monotonic()
    ref = reference(args)
    straight = time.monotonic() - start
    print(f"precision study: {straight:.1f} s on 2 threads")
    outcome = check_precision(ref, target, first, cap, step)
    if not any(n == cap and s == "max_realisations" for n, s in outcome.values()):
        fail(f"no cell ran its rounds to the cap: {outcome}")
    if not any(n == first and s == "targets_reached" for n, s in outcome.values()):
        fail(f"no cell met its targets after the first round: {outcome}")
    one = os.path.join(args.work, "one_thread")
    study(args.cdem, args.study, one, "--threads", "1")
    compare_studies(ref, one)
    p = study(args.cdem, args.study, one, "--threads", "2")  # run again: nothing to do
    if f"{sum(n for n, _ in outcome.values())} already recorded, 0 run now" not in p.stdout:
        fail(f"the study run again ran realisations: {p.stdout}")
    compare_studies(ref, one)
    out = os.path.join(args.work, "killed")
    rng = random.Random(args.seed)
    print(f"kills: seed {args.seed} (--seed to repeat)", flush=True)
    cmd = [args.cdem, "study", args.study, "-o", out, "--quiet", "--threads", "2"]
    kills_while_running(cmd, out, rng, straight, 3, moments=(0.1, 0.9))
    # and killed inside a later round: once a seeded number of records beyond the first round's
    # are there (the kill lands while the rounds are decided from them)
    total = sum(n for n, _ in outcome.values())
    first_rounds = first * len(outcome)
    for kill in range(2):
        shutil.rmtree(out, ignore_errors=True)
        target = rng.randint(first_rounds + 1, total - 1)
        p = subprocess.Popen(cmd)
        wait_for(lambda: len(valid_records(out)) >= target or p.poll() is not None, 120,
                 f"{target} records")
        p.send_signal(signal.SIGKILL)
        p.wait()
        before = valid_records(out)
        print(f"  killed with {len(before)} records (first rounds: {first_rounds})", flush=True)
        study(args.cdem, args.study, out, "--threads", "2")
        check_nothing_lost(out, before, f"later-round kill {kill + 1}")
        compare_studies(ref, out)
    if shutil.which("mpirun"):
        mpi = os.path.join(args.work, "mpi3")
        run(["mpirun", "--oversubscribe", "-n", "3", args.cdem, "study", args.study, "-o", mpi,
             "--quiet"], env=mpi_env())
        compare_studies(ref, mpi)
    else:
        print("mpirun not found: the MPI run is part mpi's (scripts/setup-debian.sh)")
    p = study(args.cdem, args.study, os.path.join(args.work, "sharded"), "--shard", "0/2",
              expect=2)
    expect_message(p, ["--shard 0/2", "precision target", "error: "], "a sharded precision study")
    p = run([args.cdem, "collect", ref])
    if f"collected {total} of {total} realisations" not in p.stdout:
        fail(f"collect: {p.stdout}")
    stats = json.loads(run([args.cdem, "stats", ref, "--json"]).stdout)
    for c in stats["cases"]:
        n = outcome[f"{c['case']}/{c['variant']}"][0]
        if c["realisations"] != n or c["n"] != n:
            fail(f"cdem stats counts {c['n']} of {c['realisations']} in {c['case']}, expected {n}")
    # a realisation of a later round re-runs alone, bit for bit
    late = [k for k, (n, _) in outcome.items() if n == cap][0].split("/")
    rerun = os.path.join(args.work, "rerun.h5")
    run([args.cdem, "run", "--from-study", ref, "--realisation", str(cap - 1), "--case", late[0],
         "--variant", late[1], "-o", rerun, "--quiet"])
    compare_h5_but_stamp(os.path.join(ref, f"records/{late[0]}/{late[1]}/r{cap - 1:06d}.h5"), rerun)
    print(f"precision: {outcome}; the same results on 1 and 2 threads, run again, killed and "
          f"resumed, over MPI")


def compare_h5_but_stamp(record, run_file):
    global SKIPPED_GROUPS
    saved = SKIPPED_GROUPS
    SKIPPED_GROUPS = SKIPPED_GROUPS | {"/study_record"}
    try:
        compare_h5(record, run_file)
    finally:
        SKIPPED_GROUPS = saved


def written_out_twin(args):
    """The cross-check study with its [[sweep]] written out as the [[variant]]s it makes."""
    text = open(args.study).read()
    at = text.index("[[sweep]]")
    return study_copy(args, "written_out.toml", [(text[at:], """[[variant]]
name = "weak"
set = ["interface.strength=1.5e8"]

[[variant]]
name = "strong"
set = ["interface.strength=450e6"]
""")])


def part_cross_check(args):
    """A study with a sweep and a cross-check (tests/data/study_cross_check.toml): every cell has
    its companion "<variant>_explicit" with the cross-check's realisations, recorded with its
    parent's seeds (unpaired variants: each parent its own) and attributes naming the parent and
    the cross-check; a companion realisation re-runs alone bit for bit; the same study with the
    sweep written out as [[variant]]s is the same study (hash) with the same records."""
    import tomllib
    k = tomllib.load(open(args.study, "rb"))["study"]["cross_check"]["realisations"]
    ref = reference(args)
    with h5py.File(os.path.join(ref, "study.h5"), "r") as f:
        cells = f["cells/single_fibre"]
        parents = [v for v in cells if "cross_check_of" not in cells[v].attrs]
        if sorted(parents) != ["strong", "weak"]:
            fail(f"the parent cells: {parents}")
        seeds = {}
        for v in parents:
            companion = cells[f"{v}_explicit"]
            a, b = cells[v]["realisations"], companion["realisations"]
            if companion.attrs["cross_check_of"] != v or \
                    companion.attrs["cross_check_name"] != "explicit":
                fail(f"{v}_explicit: attributes {dict(companion.attrs)}")
            if companion.attrs["realisations"] != k or b["status"].shape != (k,):
                fail(f"{v}_explicit: {companion.attrs['realisations']} realisations, expected {k}")
            for column in ("packing_seed", "fibre_seed"):
                if list(a[column][()][:k]) != list(b[column][()]):
                    fail(f"{v}_explicit: {column} {b[column][()]} not the parent's "
                         f"{a[column][()][:k]}")
            if any(s.decode() not in RAN for s in b["status"][()]):
                fail(f"{v}_explicit: statuses {b['status'][()]}")
            seeds[v] = list(a["packing_seed"][()])
            for r in range(k):
                record = os.path.join(ref, f"records/single_fibre/{v}_explicit/r{r:06d}.h5")
                parent = os.path.join(ref, f"records/single_fibre/{v}/r{r:06d}.h5")
                with h5py.File(record, "r") as x, h5py.File(parent, "r") as y:
                    for key in ("packing_seed", "fibre_seed"):
                        if x["study_record"].attrs[key] != y["study_record"].attrs[key]:
                            fail(f"{record}: {key} not its parent's")
                    if x["config"].attrs["toml"] == y["config"].attrs["toml"]:
                        fail(f"{record}: the same config as its parent")
            if os.path.exists(os.path.join(ref, f"records/single_fibre/{v}_explicit/r{k:06d}.h5")):
                fail(f"{v}_explicit ran more than {k} realisations")
            print(f"  {v}: peak loads {a['peak_load'][()][:k]}, explicit {b['peak_load'][()]}")
        if seeds["weak"] == seeds["strong"]:
            fail("unpaired variants share their packings")
    rerun = os.path.join(args.work, "rerun.h5")
    run([args.cdem, "run", "--from-study", ref, "--realisation", "1", "--case", "single_fibre",
         "--variant", "weak_explicit", "-o", rerun, "--quiet"])
    compare_h5_but_stamp(os.path.join(ref, "records/single_fibre/weak_explicit/r000001.h5"), rerun)
    p = run([args.cdem, "run", "--from-study", ref, "--realisation", str(k), "--case",
             "single_fibre", "--variant", "weak_explicit", "-o", rerun], expect=2)
    expect_message(p, [f"--realisation {k}", "weak_explicit", f"at most {k}"],
                   "a companion realisation beyond the cross-check's")
    twin = os.path.join(args.work, "twin")
    study(args.cdem, written_out_twin(args), twin, "--threads", "2")
    compare_studies(ref, twin)
    stats = json.loads(run([args.cdem, "stats", ref, "--json"]).stdout)
    if len(stats["cases"]) != 4:
        fail(f"cdem stats: {len(stats['cases'])} cells, expected 4")
    print("cross-check: companions on their parents' seeds; the sweep is its written-out twin")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cdem")
    ap.add_argument("study")
    ap.add_argument("work")
    ap.add_argument("part", choices=["threads", "shards", "resume", "mpi", "failure", "rerun",
                                     "refuse", "layout", "diskfull", "kills", "damaged",
                                     "quasi_static", "precision", "cross_check"])
    ap.add_argument("--seed", type=int, default=int(os.environ.get("CDEM_TEST_SEED", "20261216")))
    ap.add_argument("--kills", type=int, default=20)
    args = ap.parse_args()
    args.work = os.path.join(args.work, args.part)
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    globals()["part_" + args.part](args)
    print("PASS")


if __name__ == "__main__":
    main()
