#!/usr/bin/python3
"""ridelab sweep on the ranks of an MPI job, as a cluster user runs it (ctest Mpi.*).

  check_mpi_sweep.py --ridelab build/ridelab --mpirun /usr/bin/mpirun --work DIR identical|kill

identical: `mpirun -np 3 --oversubscribe` (a grid and samples, 2 threads per rank) writes
           sweep.csv and summary.csv byte for byte as one process does; a sweep of bad input
           exits 2 on every rank without hanging; `ridelab --version` names the MPI library.
kill:      a rank killed (SIGKILL) mid-run: mpirun ends the job, rank 0 keeps the finished cases
           (sweep.partial.csv, sweep.json "complete": false); --resume under mpirun -np 2 and
           --resume in one process both complete it, byte for byte as an uninterrupted run.
OpenMPI's allow-run-as-root variables are set for these runs only (the tests run as root in CI).
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import time

from mpi_support import ENV, fail, rank_pid, read, run


def identical(a):
    sweep = ["sweep", "data/paper.toml", "--vary", "simulation.duration_s=1,2", "--sample",
             "vehicle.body_mass_kg=uniform(400,600)", "--sample", "controllers.pid.kp=int(500,5000)",
             "--samples", "7", "--seed", "11", "--no-figures"]
    one, many = os.path.join(a.work, "one"), os.path.join(a.work, "ranks")
    run([a.ridelab] + sweep + ["--threads", "1", "--out", one])
    r = run([a.mpirun, "-np", "3", "--oversubscribe", a.ridelab] + sweep +
            ["--threads", "2", "--batch", "3", "--out", many])
    if "on 2 ranks (rank 0 hands out and writes;" not in r.stdout:
        fail("the summary line does not say the ranks:\n" + r.stdout)
    for f in ("sweep.csv", "summary.csv"):
        if read(os.path.join(one, f)) != read(os.path.join(many, f)):
            fail(f + " differs between one process and 3 ranks")
    rows = read(os.path.join(many, "sweep.csv")).count(b"\n") - 1
    if rows != 2 * 7 * 3:
        fail("%d rows, expected 42" % rows)
    # bad input on every rank: exit 2 at once, nobody waits for anybody
    t0 = time.time()
    r = run([a.mpirun, "-np", "3", "--oversubscribe", a.ridelab, "sweep", "data/paper.toml",
             "--sample", "vehicle.body_mass_kg=uniform(-1,600)", "--samples", "3", "--out",
             os.path.join(a.work, "bad")], timeout=60, expect=None)
    if r.returncode == 0 or "vehicle.body_mass_kg" not in r.stderr:
        fail("a bad sweep under mpirun: exit %d\n%s" % (r.returncode, r.stderr))
    if time.time() - t0 > 30:
        fail("a bad sweep under mpirun took %.0f s" % (time.time() - t0))
    # a rank that reads other inputs (started in another folder: data/paper.toml is not there)
    r = run([a.mpirun, "-np", "2", "--oversubscribe", a.ridelab] + sweep + ["--out", os.path.join(a.work, "other")]
            + [":", "-np", "1", "-wdir", a.work, a.ridelab] + sweep + ["--out", os.path.join(a.work, "other")],
            timeout=60, expect=None)
    if r.returncode == 0 or "does not read the inputs rank 0 reads" not in r.stderr:
        fail("a rank with other inputs: exit %d\n%s" % (r.returncode, r.stderr))
    v = run([a.ridelab, "--version"]).stdout
    if "MPI: Open MPI" not in v:
        fail("--version does not name the MPI library: " + v)
    print("3 ranks: sweep.csv and summary.csv identical to one process (%d rows); bad input "
          "exits %d in %.1f s" % (rows, r.returncode, time.time() - t0))


def kill(a):
    sweep = ["sweep", "data/iso-c-72kmh.toml", "--sample",
             "vehicle.body_mass_kg=uniform(400,600)", "--sample", "road.seed=int(1,100000)",
             "--samples", "60", "--seed", "5", "--batch", "2", "--no-figures"]
    out = os.path.join(a.work, "killed")
    p = subprocess.Popen([a.mpirun, "-np", "3", "--oversubscribe", a.ridelab] + sweep +
                         ["--threads", "1", "--out", out], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    # once the runs have started (the first progress line), a second of them, then kill rank 1:
    # mid-run (60 cases of 60 s of road take about 4 s on two ranks here)
    started, lines = False, []
    deadline = time.time() + 120
    while time.time() < deadline:
        line = p.stderr.readline()
        if not line:
            break
        lines.append(line)
        if re.search(r"sweep: 0/60 cases", line):
            started = True
            break
    if not started:
        p.kill()
        fail("the runs did not start:\n" + "".join(lines))
    time.sleep(1.0)
    done = 1
    pid = rank_pid(p.pid, 1)
    if pid is None:
        p.kill()
        fail("rank 1 not found")
    os.kill(pid, signal.SIGKILL)
    rest_out, rest_err = p.communicate(timeout=120)
    if "resume with: mpirun -np 3 " not in rest_err:
        fail("the resume command does not start with the launcher:\n" + rest_err)
    if p.returncode == 0:
        fail("mpirun exited 0 after a rank was killed")
    j = json.load(open(os.path.join(out, "sweep.json")))
    if j["complete"] or j["cases_done"] < done or j["cases_done"] >= 60:
        fail("after the kill: complete %s, %d cases kept (%d were done)\n%s" %
             (j["complete"], j["cases_done"], done, rest_err))
    kept = j["cases_done"]
    again = out + "-copy"
    shutil.copytree(out, again)
    run([a.mpirun, "-np", "2", "--oversubscribe", a.ridelab] + sweep +
        ["--threads", "2", "--out", out, "--resume"])
    run([a.ridelab] + sweep + ["--threads", "2", "--out", again, "--resume"])
    fresh = os.path.join(a.work, "uninterrupted")
    run([a.ridelab] + sweep + ["--threads", "2", "--out", fresh])
    for d in (out, again):
        if read(os.path.join(d, "sweep.csv")) != read(os.path.join(fresh, "sweep.csv")):
            fail(d + ": the resumed sweep differs from the uninterrupted one")
    print("rank 1 killed a second into the runs: %d of 60 cases kept; resumed on 2 ranks and in "
          "one process, both identical to an uninterrupted run" % kept)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ridelab", required=True)
    ap.add_argument("--mpirun", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("what", choices=["identical", "kill"])
    a = ap.parse_args()
    a.work = os.path.join(a.work, a.what)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    identical(a) if a.what == "identical" else kill(a)
    shutil.rmtree(a.work, ignore_errors=True)


if __name__ == "__main__":
    main()
