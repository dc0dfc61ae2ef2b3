"""What the MPI checks share (check_mpi_sweep.py, check_mpi_tune.py): the environment that lets
OpenMPI run as root for these runs only, running a command and failing the check, and finding the
process of one rank of one mpirun."""
import os
import subprocess
import sys

ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def run(cmd, timeout=300, expect=0):
    r = subprocess.run(cmd, env=ENV, capture_output=True, text=True, timeout=timeout)
    if expect is not None and r.returncode != expect:
        fail("%s exited %d (expected %d)\n%s\n%s" % (" ".join(cmd), r.returncode, expect, r.stdout,
                                                   r.stderr))
    return r


def read(p):
    with open(p, "rb") as f:
        return f.read()


def parent_of(pid):
    try:
        stat = read("/proc/%d/stat" % pid).decode()
    except OSError:
        return None
    return int(stat[stat.rindex(")") + 2:].split()[1])


def rank_pid(mpirun, rank):
    """The pid of the ridelab process of `rank` started by this mpirun (a descendant of it: other
    tests may run their own)."""
    for p in os.listdir("/proc"):
        if not p.isdigit():
            continue
        try:
            env = read("/proc/%s/environ" % p)
            cmd = read("/proc/%s/cmdline" % p)
        except OSError:
            continue
        if b"ridelab" not in cmd or ("OMPI_COMM_WORLD_RANK=%d\0" % rank).encode() not in env:
            continue
        q = int(p)
        for _ in range(4):  # mpirun -> (orted) -> rank
            q = parent_of(q)
            if q == mpirun:
                return int(p)
            if not q:
                break
    return None
