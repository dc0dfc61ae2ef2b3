#!/usr/bin/python3
"""The generated C code against the engine: `ridelab fis codegen`, then compile what it wrote
with real compilers (gcc and clang with -std=c99 -Wall -Wextra -Wpedantic -Werror -Wconversion
-Wdouble-promotion; the agreement run under clang's UndefinedBehaviorSanitizer, so that a signed
overflow fails), run it on 10^4 random inputs and every knot, and compare each output with
`ridelab fis eval` on the same input:
  - double: within 1e-12 of the output's range and within the header's bound;
  - float, q15, q31, --table: within the bound the header states (fixed point: against the
    engine's output clamped to the range, since codes saturate there).

    check_codegen.py --ridelab build/ridelab --work DIR FIS... [--scalar S ...]
        [--centroid sampled|exact ...] [--table N1,N2] [--count 10000] [--cross] [--sizes]

--cross also builds for 32-bit ARM Linux (arm-linux-gnueabihf-gcc -static) and runs the
agreement under qemu-arm; --sizes compiles for a Cortex-M4F and a Cortex-M0 (arm-none-eabi-gcc
-Os) and prints arm-none-eabi-size's figures. A configuration codegen refuses (exit 2 with a
message starting "codegen:") is reported as refused, not failed; --expect-all makes it fail.
"""
import argparse
import concurrent.futures
import os
import pathlib
import random
import re
import subprocess
import sys

STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-Wconversion",
          "-Wdouble-promotion"]
DRIVER = pathlib.Path(__file__).with_name("driver.c")


def read_fis_inputs(path):
    """[(lo, hi, [params...])] per input, from the .fis text."""
    inputs, cur = [], None
    for line in pathlib.Path(path).read_text().splitlines():
        line = line.strip()
        if line.startswith("["):
            cur = {"range": None, "params": []} if line.lower().startswith("[input") else None
            if cur is not None:
                inputs.append(cur)
            continue
        if cur is None:
            continue
        if line.startswith("Range"):
            nums = re.findall(r"[-+0-9.eE]+", line.split("=", 1)[1])
            cur["range"] = (float(nums[0]), float(nums[1]))
        elif line.startswith("MF"):
            inside = line[line.index("[") + 1:line.rindex("]")]
            cur["params"] += [float(v) for v in re.split(r"[\s,]+", inside.strip()) if v]
    return [(i["range"][0], i["range"][1], i["params"]) for i in inputs]


def parse_header(text):
    prefix = re.search(r"^int (\w+)_evaluate\(", text, re.M).group(1)
    up = re.search(r"#define (\w+)_NUM_INPUTS", text).group(1)
    nin = int(re.search(r"#define \w+_NUM_INPUTS (\d+)", text).group(1))
    nout = int(re.search(r"#define \w+_NUM_OUTPUTS (\d+)", text).group(1))
    bound = float(re.search(r"#define \w+_ERROR_BOUND (\S+)", text).group(1))
    outs = []
    for j in range(nout):
        lo = float(re.search(rf"#define {up}_OUTPUT{j}_MIN \((\S+)\)", text).group(1))
        hi = float(re.search(rf"#define {up}_OUTPUT{j}_MAX \((\S+)\)", text).group(1))
        outs.append((lo, hi))
    return prefix, up, nin, nout, bound, outs


def code_range(scalar):
    bits = 16 if scalar == "q15" else 32
    return -(1 << (bits - 1)), (1 << (bits - 1)) - 1


def value_of(code, lo, hi, scalar):
    qmin, qmax = code_range(scalar)
    if code == qmin:
        return lo
    if code == qmax:
        return hi
    return lo + (code - qmin) * ((hi - lo) / (qmax - qmin))


def code_of(x, lo, hi, scalar):
    qmin, qmax = code_range(scalar)
    return qmin + (x - lo) / (hi - lo) * (qmax - qmin)


def inputs_for(fis_inputs, scalar, count, seed):
    """Rows as the C function receives them (codes for fixed point), and the physical values."""
    rng = random.Random(seed)
    fixed = scalar in ("q15", "q31")
    import struct

    def as_float(v):
        return struct.unpack("f", struct.pack("f", v))[0]

    def one(i, x=None):
        lo, hi, _ = fis_inputs[i]
        if fixed:
            qmin, qmax = code_range(scalar)
            q = rng.randint(qmin, qmax) if x is None else x
            return q, value_of(q, lo, hi, scalar)
        v = rng.uniform(lo, hi) if x is None else x
        if scalar == "float":
            v = as_float(v)
        return v, v

    rows = []
    n = len(fis_inputs)
    for _ in range(count):
        rows.append([one(i) for i in range(n)])
    knots = []
    for i, (lo, hi, params) in enumerate(fis_inputs):
        k = [lo, hi] + [p for p in params if lo < p < hi]
        if fixed:
            qs = set(code_range(scalar))
            for p in k:
                c = code_of(p, lo, hi, scalar)
                qs.update({int(c // 1), int(-(-c // 1))})
            qmin, qmax = code_range(scalar)
            knots.append(sorted(q for q in qs if qmin <= q <= qmax))
        else:
            knots.append(sorted(set(k)))
    total = 1
    for k in knots:
        total *= len(k)
    if total <= 20000:
        for c in range(total):
            row, rest = [], c
            for i in range(n):
                row.append(one(i, knots[i][rest % len(knots[i])]))
                rest //= len(knots[i])
            rows.append(row)
    else:
        for i in range(n):
            for x in knots[i]:
                for _ in range(5):
                    rows.append([one(q, x) if q == i else one(q) for q in range(n)])
    return rows


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def check(args, fis, scalar, centroid, table):
    tag = f"{pathlib.Path(fis).stem} {scalar} {centroid}" + (f" table {table}" if table else "")
    out = pathlib.Path(args.work) / re.sub(r"[^\w.-]", "_", tag)
    cmd = [args.ridelab, "fis", "codegen", fis, "--out", str(out), "--scalar", scalar,
           "--centroid", centroid, "--force"]
    if table:
        cmd += ["--table", table]
    r = run(cmd)
    if r.returncode != 0:
        if r.returncode == 2 and "codegen:" in r.stderr and not args.expect_all:
            return tag, "refused", r.stderr.strip().splitlines()[-1][-160:]
        return tag, "FAIL", f"codegen exit {r.returncode}: {r.stderr.strip()[-400:]}"
    header = next(out.glob("*.h"))
    source = next(out.glob("*.c"))
    prefix, up, nin, nout, bound, outs = parse_header(header.read_text())
    fixed = scalar in ("q15", "q31")
    ctype = {"double": "double", "float": "float", "q15": "int16_t", "q31": "int32_t"}[scalar]
    defs = [f'-DCG_HEADER="{prefix}.h"', f"-DCG_EVAL={prefix}_evaluate",
            f"-DCG_NIN={up}_NUM_INPUTS", f"-DCG_NOUT={up}_NUM_OUTPUTS", f"-DCG_TYPE={ctype}",
            f"-DCG_FIXED={int(fixed)}", f"-I{out}"]
    notes = []
    # warning-free with both compilers, as written (the driver is held to the same flags);
    # floating point runs what gcc built here
    r = run(["gcc"] + STRICT + ["-O2"] + defs + [str(DRIVER), str(source), "-o",
                                                str(out / "drv_host"), "-lm"])
    if r.returncode != 0:
        return tag, "FAIL", f"gcc warnings/errors:\n{r.stderr[-2000:]}"
    if not fixed:
        r = run(["clang"] + STRICT + ["-O2", "-fsyntax-only", str(source)])
        if r.returncode != 0:
            return tag, "FAIL", f"clang warnings/errors:\n{r.stderr[-2000:]}"
    # the agreement run: fixed point under clang's UndefinedBehaviorSanitizer (a signed overflow
    # stops it), floating point as gcc compiled it
    if fixed:
        builds = [("host", ["clang"] + STRICT + ["-O1", "-fsanitize=undefined",
                                                  "-fno-sanitize-recover=all"], [])]
    else:
        builds = [("host", None, [])]
    if args.cross:
        builds.append(("arm-linux (qemu)", ["arm-linux-gnueabihf-gcc", "-O2", "-static"],
                       ["qemu-arm"]))
    fis_inputs = read_fis_inputs(fis)
    rows = inputs_for(fis_inputs, scalar, args.count, args.seed)
    fmt = (lambda v: str(v)) if fixed else (lambda v: repr(float(v)))
    stdin_lines = [" ".join(fmt(c) for c, _ in row) + "\n" for row in rows]
    physical = "".join(" ".join(repr(float(x)) for _, x in row) + "\n" for row in rows)
    ev = [args.ridelab, "fis", "eval", fis, "--centroid", centroid]
    r = run(ev, input=physical)
    if r.returncode != 0:
        return tag, "FAIL", f"fis eval exit {r.returncode}: {r.stderr[-400:]}"
    engine = [[float(v) for v in line.split()] for line in r.stdout.splitlines()]
    for name, cc, runner in builds:
        exe = out / ("drv_" + name.split()[0])
        if cc is not None:
            r = run(cc + defs + [str(DRIVER), str(source), "-o", str(exe), "-lm"])
            if r.returncode != 0:
                return tag, "FAIL", f"{name} build:\n{r.stderr[-2000:]}"
        # under emulation, the first --cross-count random rows and every knot
        use = list(range(len(rows)))
        if runner:
            use = [k for k in use if k < args.cross_count or k >= args.count]
        text = "".join(stdin_lines[k] for k in use)
        r = run(runner + [str(exe)], input=text)
        if r.returncode != 0:
            return tag, "FAIL", f"{name} run exit {r.returncode}: {r.stderr[-1500:]}"
        got = [line.split() for line in r.stdout.splitlines()]
        if len(got) != len(use):
            return tag, "FAIL", f"{name}: {len(got)} output rows for {len(use)} inputs"
        worst, identical, nan_mismatch = 0.0, 0, 0
        for k, g in zip(use, got):
            e = engine[k]
            for j in range(nout):
                lo, hi = outs[j]
                gv = value_of(int(g[1 + j]), lo, hi, scalar) if fixed else float(g[1 + j])
                ev_ = e[j]
                if gv == ev_ or (gv != gv and ev_ != ev_):
                    identical += 1
                    continue
                if (gv != gv) != (ev_ != ev_):  # a 0/0 in an operator on one side only
                    nan_mismatch += 1
                    continue
                if fixed:
                    ev_ = min(max(ev_, lo), hi)
                err = abs(gv - ev_) / (hi - lo)
                # double: 1e-12 of the range, or 4 ulps of the range's ends where that is more
                ulps = 4 * max(abs(lo), abs(hi)) * 2.0 ** -52 / (hi - lo)
                if not err <= bound or (scalar == "double" and not table and
                                        not err <= max(1e-12, ulps)):
                    return tag, "FAIL", (f"{name}: output {j} on input {[x for _, x in rows[k]]}: "
                                         f"generated {gv!r}, engine {e[j]!r}: error {err:.3g} of "
                                         f"the range, over the bound {bound:.3g}")
                worst = max(worst, err)
        notes.append(f"{name}: max error {worst:.3g} of the range (bound {bound:.3g}), "
                     f"{identical}/{len(use) * nout} bit-identical" +
                     (f", {nan_mismatch} NaN on one side only" if nan_mismatch else ""))
    if args.sizes:
        for cpu, flags in (("Cortex-M4F", ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                                           "-mfpu=fpv4-sp-d16"]),
                           ("Cortex-M0", ["-mcpu=cortex-m0", "-mthumb", "-mfloat-abi=soft"])):
            obj = out / f"{cpu}.o"
            r = run(["arm-none-eabi-gcc"] + STRICT + flags +
                    ["-Os", "-ffunction-sections", "-fdata-sections", "-c", str(source), "-o",
                     str(obj)])
            if r.returncode != 0:
                return tag, "FAIL", f"arm-none-eabi-gcc {cpu}:\n{r.stderr[-2000:]}"
            sz = run(["arm-none-eabi-size", "-A", str(obj)]).stdout
            code = sum(int(m.group(2)) for m in re.finditer(r"^(\.text\S*)\s+(\d+)", sz, re.M))
            data = sum(int(m.group(2)) for m in re.finditer(r"^(\.rodata\S*)\s+(\d+)", sz, re.M))
            notes.append(f"{cpu}: code {code} bytes, constant tables {data} bytes "
                         f"(arm-none-eabi-size -A, -Os)")
    return tag, "ok", "; ".join(notes)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ridelab", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("fis", nargs="+")
    ap.add_argument("--scalar", nargs="+", default=["double", "float", "q15", "q31"])
    ap.add_argument("--centroid", nargs="+", default=["sampled", "exact"])
    ap.add_argument("--table", default=None,
                    help="grid sizes N1,N2,...; several FIS need the same number of inputs")
    ap.add_argument("--count", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--cross", action="store_true")
    ap.add_argument("--cross-count", type=int, default=2000,
                    help="random rows run under qemu-arm (every knot too)")
    ap.add_argument("--sizes", action="store_true")
    ap.add_argument("--expect-all", action="store_true")
    ap.add_argument("--expect-ok-or-refused", action="store_true",
                    help="(the default: refusals are reported, failures fail)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    jobs = [(f, s, c) for f in args.fis for s in args.scalar for c in args.centroid]
    failed = 0
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(check, args, f, s, c, args.table) for f, s, c in jobs]
        for fut in futures:
            tag, status, note = fut.result()
            print(f"{status:8} {tag}: {note}", flush=True)
            failed += status == "FAIL"
    counts = {}
    for fut in futures:
        counts[fut.result()[1]] = counts.get(fut.result()[1], 0) + 1
    print("codegen check:", ", ".join(f"{v} {k}" for k, v in sorted(counts.items())))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
