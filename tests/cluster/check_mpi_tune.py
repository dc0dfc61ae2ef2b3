#!/usr/bin/python3
"""ridelab tune on the ranks of an MPI job, as a cluster user runs it (ctest Mpi.Tune*).

  check_mpi_tune.py --ridelab build/ridelab --mpirun /usr/bin/mpirun --work DIR identical|kill

identical: `mpirun -np 3 --oversubscribe ... --threads 1` and one process with --threads 3 (the
           same 3 islands) write best.toml, history.csv, evaluations.csv, comparison.csv and
           checkpoint.toml byte for byte alike, with --migrate-every along the ring of islands and
           without (and nsga2's pareto.csv); bad input, a refused output folder and a rank run in
           another folder (other inputs) each end every rank with exit 2, quickly.
kill:      a rank killed (SIGKILL) mid-run: mpirun ends the job, rank 0 says what it kept and how
           to continue; --resume on 3 ranks and --resume in one process with 3 threads both end
           byte for byte as an uninterrupted run.
OpenMPI's allow-run-as-root variables are set for these runs only (the tests run as root in CI).
"""
import argparse
import os
import re
import shutil
import signal
import subprocess
import sys
import time

from mpi_support import ENV, fail, rank_pid, read, run


FILES = ("best.toml", "history.csv", "evaluations.csv", "comparison.csv", "checkpoint.toml")


def same(a, b, files, what):
    for f in files:
        if read(os.path.join(a, f)) != read(os.path.join(b, f)):
            fail("%s: %s differs between %s and %s" % (what, f, a, b))


def identical(a):
    cases = [
        ("pid-pso-ring", ["--controller", "pid", "--var", "kp=0:20000", "--var", "kd=0:5000",
                          "--objective", "aw", "--algorithm", "pso", "--migrate-every", "2"], FILES),
        ("pid-ga", ["--controller", "pid", "--var", "kp=0:20000", "--var", "ki=0:2000",
                    "--objective", "aw + 0.1*travel_rms", "--constraint", "travel_margin_m>=0",
                    "--algorithm", "ga"], FILES),
        ("pid-nsga2-ring", ["--controller", "pid", "--var", "kp=0:20000", "--var", "kd=0:5000",
                            "--objective", "aw;travel_rms", "--algorithm", "nsga2",
                            "--migrate-every", "3"], FILES[:2] + FILES[3:] + ("pareto.csv",)),
    ]
    lines = []
    for name, args, files in cases:
        tune = ["tune", "data/paper.toml"] + args + ["--generations", "6", "--population", "8",
                                                     "--seed", "4"]
        one, many = os.path.join(a.work, name + "-one"), os.path.join(a.work, name + "-ranks")
        run([a.ridelab] + tune + ["--threads", "3", "--out", one])
        r = run([a.mpirun, "-np", "3", "--oversubscribe", a.ridelab] + tune +
                ["--threads", "1", "--out", many])
        if "3 islands on 3 ranks x 1 thread" not in r.stdout:
            fail("the summary line does not say the ranks:\n" + r.stdout)
        if r.stderr.count("tune: generation 6/6") != 1:
            fail("only rank 0 should report progress:\n" + r.stderr)
        same(one, many, files, name)
        lines.append(name)
    # migration changes the run: the same tune without it ends elsewhere
    tune = ["tune", "data/paper.toml"] + cases[0][1][:-2] + ["--generations", "6", "--population",
                                                             "8", "--seed", "4", "--threads", "3"]
    alone = os.path.join(a.work, "no-ring")
    run([a.ridelab] + tune + ["--out", alone])
    if read(os.path.join(alone, "history.csv")) == read(os.path.join(a.work, "pid-pso-ring-one",
                                                                     "history.csv")):
        fail("--migrate-every 2 changed nothing")
    # bad input: every rank exits 2 at once, rank 0 says why, once
    t0 = time.time()
    bad = [a.mpirun, "-np", "3", "--oversubscribe", a.ridelab, "tune", "data/paper.toml",
           "--controller", "pid", "--var", "kp=0:20000", "--objective", "aw", "--generations", "2",
           "--population", "4"]
    r = run(bad + ["--var", "nonsense=1:2", "--out", os.path.join(a.work, "bad")], 60, None)
    if r.returncode != 2 or r.stderr.count("nonsense") != 1:
        fail("a bad tune under mpirun: exit %d\n%s" % (r.returncode, r.stderr))
    # an output folder ridelab did not make: refused on rank 0, the others leave too
    mine = os.path.join(a.work, "users-folder")
    os.makedirs(mine)
    with open(os.path.join(mine, "notes.txt"), "w") as f:
        f.write("mine\n")
    r = run(bad + ["--out", mine], 60, None)
    if r.returncode != 2 or "ridelab did not" not in r.stderr and "not made by ridelab" not in r.stderr:
        fail("a refused folder under mpirun: exit %d\n%s" % (r.returncode, r.stderr))
    if read(os.path.join(mine, "notes.txt")) != b"mine\n" or os.listdir(mine) != ["notes.txt"]:
        fail("the user's folder was touched: %s" % os.listdir(mine))
    # a rank started in another folder reads other inputs (data/paper.toml is not there)
    other = os.path.join(a.work, "other")
    cmd = bad[4:] + ["--out", other]
    r = run([a.mpirun, "-np", "2", "--oversubscribe", a.ridelab] + cmd[1:] +
            [":", "-np", "1", "-wdir", a.work, a.ridelab] + cmd[1:], 60, None)
    if r.returncode == 0 or "rank 2" not in r.stderr:
        fail("a rank with other inputs: exit %d\n%s" % (r.returncode, r.stderr))
    if time.time() - t0 > 60:
        fail("the bad runs under mpirun took %.0f s" % (time.time() - t0))
    print("3 ranks x 1 thread: %s byte for byte as 1 process x 3 threads; bad input, a refused "
          "folder and other inputs end every rank (%.1f s)" % (", ".join(lines), time.time() - t0))


def generations_done(out):
    try:
        m = re.search(r"generations_done = (\d+)", read(os.path.join(out, "checkpoint.toml")).decode())
    except OSError:
        return 0
    return int(m.group(1)) if m else 0


KILL_TUNE = ["tune", "data/tune.toml", "--controller", "pid", "--var", "kp=0:20000", "--var",
             "kd=0:5000", "--objective", "aw", "--algorithm", "pso", "--generations", "20",
             "--population", "6", "--seed", "1", "--migrate-every", "5"]


def killed_run(a, out):
    """Runs the tune on 3 ranks into `out`, SIGKILLs rank 2 once 3 generations are kept, and
    returns rank 0's stderr."""
    p = subprocess.Popen([a.mpirun, "-np", "3", "--oversubscribe", a.ridelab] + KILL_TUNE +
                         ["--threads", "1", "--out", out], env=ENV, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while generations_done(out) < 3 and time.time() < deadline and p.poll() is None:
        time.sleep(0.05)
    kept = generations_done(out)
    if kept < 3:
        p.kill()
        fail("the tune did not get going: %s" % (p.communicate()[1]))
    pid = rank_pid(p.pid, 2)
    if pid is None:
        p.kill()
        fail("rank 2 not found")
    os.kill(pid, signal.SIGKILL)
    _, err = p.communicate(timeout=120)
    if p.returncode == 0:
        fail("mpirun exited 0 after a rank was killed")
    kept = generations_done(out)
    if not 3 <= kept < 20:
        fail("after the kill the checkpoint holds %d generations\n%s" % (kept, err))
    return err


def says_how_to_continue(err):
    return "continue with: mpirun -np 3 " in err and "--resume" in err


def kill(a):
    tune = KILL_TUNE
    out = os.path.join(a.work, "killed")
    err = killed_run(a, out)
    if not says_how_to_continue(err):
        # mpirun SIGKILLs the other ranks 1 s after its SIGTERM (odls_base_sigkill_timeout); on a
        # machine loaded by other tests rank 0 can miss that second. Once may be the load; twice
        # in a row is a fault.
        print("rank 0 did not say how to continue (try 1 of 2):\n" + err, file=sys.stderr)
        out = os.path.join(a.work, "killed-again")
        err = killed_run(a, out)
        if not says_how_to_continue(err):
            fail("rank 0 does not say how to continue:\n" + err)
    kept = generations_done(out)
    again = out + "-copy"
    shutil.copytree(out, again)
    r = run([a.mpirun, "-np", "3", "--oversubscribe", a.ridelab] + tune +
            ["--threads", "1", "--out", out, "--resume"])
    if "resuming" not in r.stderr:
        fail("--resume did not resume:\n" + r.stderr)
    run([a.ridelab] + tune + ["--threads", "3", "--out", again, "--resume"])
    fresh = os.path.join(a.work, "uninterrupted")
    run([a.ridelab] + tune + ["--threads", "3", "--out", fresh])
    same(out, fresh, FILES, "resumed on 3 ranks")
    same(again, fresh, FILES, "resumed in one process")
    print("rank 2 killed after %d of 20 generations were kept; resumed on 3 ranks and in one "
          "process with 3 threads, both byte for byte as an uninterrupted run" % kept)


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
