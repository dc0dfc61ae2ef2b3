#!/usr/bin/python3
"""Runs the example of docs/codegen.md as written (the ```sh block between the codegen-example
markers) in a temporary folder where build/ridelab and data/ are this build's, and checks that
the program prints what the block's comment says it prints.

    docs_example.py RIDELAB_BINARY SOURCE_DIR
"""
import os
import pathlib
import re
import subprocess
import sys
import tempfile


def main():
    ridelab, source = pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2]).resolve()
    doc = (source / "docs" / "codegen.md").read_text()
    block = re.search(r"<!-- codegen-example.*?-->\s*```sh\n(.*?)```\s*<!-- /codegen-example -->",
                      doc, re.S)
    if not block:
        print("docs/codegen.md: no codegen-example block")
        return 1
    script = block.group(1)
    expected = re.search(r"^\./paper_demo\s+# (.*)$", script, re.M).group(1).strip()
    with tempfile.TemporaryDirectory() as tmp:
        t = pathlib.Path(tmp)
        (t / "build").mkdir()
        os.symlink(ridelab, t / "build" / "ridelab")
        os.symlink(source / "data", t / "data")
        r = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=t, capture_output=True,
                           text=True)
        print(r.stdout)
        print(r.stderr, file=sys.stderr)
        if r.returncode != 0:
            print(f"the example failed: exit {r.returncode}")
            return 1
        if expected not in r.stdout:
            print(f"the example printed no line '{expected}'")
            return 1
    print("docs/codegen.md's example runs as written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
