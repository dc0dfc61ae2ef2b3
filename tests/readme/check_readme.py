#!/usr/bin/python3
"""Runs every command of README.md as written, so that the README cannot rot.

    check_readme.py RIDELAB_BINARY PYTHON_DIR SOURCE_DIR

Every ```sh block of the README is a list of commands (a line ending in a backslash continues on
the next; `# ...` is a comment). The two commands of a fresh machine, `make reproduce` and
`make test`, are what CI runs on a clean clone (.ci/run), so here they are only checked to be
those two and to be targets of the Makefile; every other command runs in a temporary folder
where build/ridelab, build/python and data/ are this build's and the source's, and must exit 0.
A command with `--out DIR` must leave DIR as a ridelab result folder (its .ridelab-output list
names files that exist). Every ```python block runs with the interpreter its first line names
(`# PYTHONPATH=build/python /usr/bin/python3`) and must exit 0.
"""
import os
import pathlib
import re
import shlex
import subprocess
import sys
import tempfile

FRESH_MACHINE = ["make reproduce", "make test"]


def blocks(text, language):
    return re.findall(r"^```" + language + r"\n(.*?)^```", text, re.S | re.M)


def commands(block):
    out, pending = [], ""
    for line in block.splitlines():
        line = line.rstrip()
        if not pending and (not line.strip() or line.lstrip().startswith("#")):
            continue
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        out.append(pending + line)
        pending = ""
    if pending:
        out.append(pending)
    return out


def strip_comment(command):
    # a trailing `# ...` outside quotes is the README's explanation, not part of the command
    lexer = shlex.shlex(command, posix=True, punctuation_chars=False)
    lexer.whitespace_split = True
    lexer.commenters = "#"
    return " ".join(shlex.quote(t) for t in lexer)


def check_out_folder(work, command):
    words = shlex.split(command, comments=True)
    failures = []
    for i, w in enumerate(words):
        if w == "--out" and i + 1 < len(words):
            folder = work / words[i + 1]
            listing = folder / ".ridelab-output"
            if not listing.is_file():
                failures.append(f"{command}: {words[i + 1]} holds no .ridelab-output")
                continue
            for name in listing.read_text().split("\n"):
                name = name.strip()
                if name and not name.startswith("#") and not (folder / name).exists():
                    failures.append(f"{command}: {words[i + 1]}/{name} is listed but missing")
    return failures


def main():
    ridelab, python_dir, source = (pathlib.Path(a).resolve() for a in sys.argv[1:4])
    readme = (source / "README.md").read_text()
    makefile = (source / "Makefile").read_text()
    failures = []
    ran = 0
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        (work / "build").mkdir()
        os.symlink(ridelab, work / "build" / "ridelab")
        os.symlink(python_dir, work / "build" / "python")
        os.symlink(source / "data", work / "data")
        env = dict(os.environ)
        env.pop("PYTHONPATH", None)
        fresh = []
        for block in blocks(readme, "sh"):
            for command in commands(block):
                bare = strip_comment(command)
                if bare.startswith("make "):
                    fresh.append(bare)
                    target = bare.split()[1]
                    if not re.search(rf"^{re.escape(target)}:", makefile, re.M):
                        failures.append(f"{bare}: no such target in the Makefile")
                    continue
                ran += 1
                print(f"$ {bare}", flush=True)
                r = subprocess.run(["bash", "-euo", "pipefail", "-c", bare], cwd=work, env=env,
                                   capture_output=True, text=True, timeout=900)
                if r.returncode != 0:
                    failures.append(f"{bare}: exit {r.returncode}\n{r.stdout[-2000:]}"
                                    f"{r.stderr[-2000:]}")
                    continue
                failures += check_out_folder(work, bare)
        if fresh != FRESH_MACHINE:
            failures.append(f"the README's make commands are {fresh}, not {FRESH_MACHINE}")
        for block in blocks(readme, "python"):
            first = block.splitlines()[0] if block.strip() else ""
            m = re.match(r"#\s*PYTHONPATH=(\S+)\s+(\S+)\s*$", first)
            if not m:
                failures.append(f"a python block does not start with '# PYTHONPATH=... "
                                f"INTERPRETER': {first!r}")
                continue
            ran += 1
            print(f"$ PYTHONPATH={m.group(1)} {m.group(2)} <<'EOF' ...", flush=True)
            r = subprocess.run([m.group(2), "-"], input=block, cwd=work, text=True,
                               env=dict(env, PYTHONPATH=str(work / m.group(1))),
                               capture_output=True, timeout=900)
            if r.returncode != 0:
                failures.append(f"the python block: exit {r.returncode}\n{r.stderr[-3000:]}")
    if ran == 0:
        failures.append("the README has no command to run")
    for f in failures:
        print(f"FAILED: {f}")
    if failures:
        return 1
    print(f"README.md: {ran} commands and blocks run as written, and the two make commands")
    return 0


if __name__ == "__main__":
    sys.exit(main())
