"""Every number two commands share is the same double (issue: one path from a scenario to its
numbers). For each shipped scenario:

- `ridelab simulate` writes metrics.json;
- a one-case `ridelab sweep` of the same file (its duration "varied" to the value it has) writes
  sweep.csv: every metric column of every controller must be metrics.json's number, bit for bit;
- Python's `ridelab.Scenario(path).run()` must give metrics.json's numbers;
- where the scenario has a tunable controller (a pid's kp, a fuzzy kind's output_scale), a
  one-generation `ridelab tune` (nsga2, several metrics as its objectives) writes
  evaluations.csv: the objectives of its first evaluations must be what Python's run and a
  `sweep --vary` of the same key at the same values give.

Usage: check_agreement.py --ridelab build-ci/ridelab --python build-ci/python --work DIR
       [--tune-limit N] SCENARIO...
"""
import argparse
import csv
import json
import math
import os
import shutil
import struct
import subprocess
import sys

SIGNALS = (("deflection", "m"), ("velocity", "m_s"), ("acceleration", "m_s2"))
TUNE_METRICS = ["acceleration_width_m_s2", "deflection_max_m", "iso2631_aw_m_s2",
                "travel_rms_m", "force_rms_N"]
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL: " + msg, file=sys.stderr)


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        raise RuntimeError("%s exited %d\n%s%s" % (" ".join(cmd), r.returncode, r.stdout,
                                                   r.stderr))
    return r


def bits(v):
    """The double's bits; every NaN (null, "nan", "", None) as one value."""
    if v is None or v == "":
        return "nan"
    v = float(v)
    if math.isnan(v):
        return "nan"
    return struct.pack("<d", v).hex()


def json_values(system):
    """A system's numbers of metrics.json under the catalog's names."""
    out = {}
    for sig, unit in SIGNALS:
        for stat in ("max", "min", "width"):
            out["%s_%s_%s" % (sig, stat, unit)] = system[sig][stat]
    for name, v in system["ride"].items():
        if isinstance(v, (int, float)) and not isinstance(v, bool) or v is None:
            out[name] = v
    out["no_rule_fired_samples"] = system.get("no_rule_fired_samples", 0)
    return out


def compare(what, a, b, names=None):
    """Every name both hold (or `names`) has the same bits in `a` and `b`; returns how many."""
    shared = names if names is not None else [n for n in a if n in b]
    n = 0
    for name in shared:
        if name not in a or name not in b:
            fail("%s: %s is missing from one side" % (what, name))
            continue
        if bits(a[name]) != bits(b[name]):
            fail("%s: %s differs: %r against %r" % (what, name, a[name], b[name]))
        n += 1
    return n


def tunable(scn):
    """(controller, key, value) of a controller whose gain tune can vary, or None."""
    for name in scn.controllers.names():
        c = scn.controllers[name]
        for key in ("kp", "output_scale"):
            if key in c.keys():
                try:
                    v = float(c[key])
                except (TypeError, ValueError):
                    continue
                if v > 0 and math.isfinite(v):
                    return name, key, v
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ridelab", required=True)
    ap.add_argument("--python", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--tune-limit", type=int, default=1000)
    ap.add_argument("scenarios", nargs="+")
    a = ap.parse_args()
    sys.path.insert(0, a.python)
    import ridelab  # noqa: E402

    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    counts = {"simulate-sweep": 0, "simulate-python": 0, "tune-python": 0, "tune-sweep": 0}
    tuned = 0
    for i, path in enumerate(a.scenarios):
        here = os.path.join(a.work, "%02d" % i)
        try:
            run([a.ridelab, "simulate", path, "--no-figures", "--out", here + "-sim"])
        except RuntimeError as e:
            fail("%s: simulate failed: %s" % (path, e))
            continue
        with open(os.path.join(here + "-sim", "metrics.json")) as f:
            j = json.load(f)
        sim = {name: json_values(s) for name, s in j["systems"].items()}

        # a one-case sweep of the same file
        duration = repr(float(j["scenario"]["duration_s"]))
        run([a.ridelab, "sweep", path, "--vary", "simulation.duration_s=" + duration,
             "--threads", "1", "--out", here + "-sweep"])
        with open(os.path.join(here + "-sweep", "sweep.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        for row in rows:
            name = row["controller"]
            if row["status"] != "ok":
                fail("%s: sweep's %s: %s" % (path, name, row["status"]))
                continue
            metrics = {k: v for k, v in row.items()
                       if k not in ("case", "controller", "status", "simulation.duration_s")}
            missing = [k for k in sim[name] if k not in metrics]
            if missing:
                fail("%s: sweep lacks %s of simulate's metrics: %s" % (path, len(missing),
                                                                       ", ".join(missing)))
            counts["simulate-sweep"] += compare("%s: %s: simulate vs sweep" % (path, name),
                                                sim[name], metrics)

        # Python
        scn = ridelab.Scenario(path)
        study = scn.run(traces=False)
        for name, r in study.items():
            counts["simulate-python"] += compare("%s: %s: simulate vs Python" % (path, name),
                                                 sim[name], json_values(r.metrics))

        # a one-generation tune, its first evaluations run again by Python and by a sweep
        t = tunable(scn)
        if t is None or tuned >= a.tune_limit:
            continue
        tuned += 1
        controller, key, v = t
        out = here + "-tune"
        run([a.ridelab, "tune", path, "--controller", controller, "--var",
             "%s=%r:%r" % (key, 0.5 * v, 1.5 * v), "--algorithm", "nsga2",
             "--objective", ";".join(TUNE_METRICS), "--generations", "1", "--population", "8",
             "--threads", "1", "--seed", "3", "--out", out])
        with open(os.path.join(out, "evaluations.csv"), newline="") as f:
            evals = [e for e in csv.DictReader(f) if e["run_ok"] == "1"][:2]
        if not evals:
            fail("%s: tune made no successful evaluation" % path)
            continue
        xs = [e[key] for e in evals]
        run([a.ridelab, "sweep", path, "--vary",
             "controllers.%s.%s=%s" % (controller, key, ",".join(xs)), "--threads", "1",
             "--out", out + "-sweep"])
        with open(os.path.join(out + "-sweep", "sweep.csv"), newline="") as f:
            swept = [r for r in csv.DictReader(f) if r["controller"] == controller]
        for e, s in zip(evals, swept):
            objectives = {m: e["objective_%d" % (k + 1)] for k, m in enumerate(TUNE_METRICS)}
            other = ridelab.Scenario(path)
            other.controllers[controller][key] = float(e[key])
            py = json_values(other.run(traces=False)[controller].metrics)
            what = "%s: %s at %s=%s" % (path, controller, key, e[key])
            counts["tune-python"] += compare(what + ": tune vs Python", objectives, py,
                                             TUNE_METRICS)
            counts["tune-sweep"] += compare(what + ": tune vs sweep", objectives, s,
                                            TUNE_METRICS)
    print("%d scenarios, %d of them tuned; numbers compared bit for bit: %s" % (
        len(a.scenarios), tuned, ", ".join("%s %d" % kv for kv in counts.items())))
    if failures:
        print("%d disagreements" % len(failures), file=sys.stderr)
        sys.exit(1)
    shutil.rmtree(a.work, ignore_errors=True)


if __name__ == "__main__":
    main()
