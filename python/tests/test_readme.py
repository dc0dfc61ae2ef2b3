"""What the README promises a Python user whose `python3` is not Debian's (a pyenv, a venv
without numpy): `import ridelab` says what is wrong and names /usr/bin/python3. (The README's
own blocks run as written in Docs.ReadmeCommandsRun, tests/readme/check_readme.py.)"""

import os
import subprocess
import sys


def _import_with(prelude):
    return subprocess.run([sys.executable, "-c", prelude + "\nimport ridelab"],
                          capture_output=True, text=True, env=dict(os.environ), timeout=120)


def test_an_interpreter_without_numpy_is_told_to_use_debians():
    # sys.modules["numpy"] = None makes `import numpy` fail as it fails where numpy is absent
    p = _import_with("import sys; sys.modules['numpy'] = None")
    assert p.returncode != 0
    assert "ModuleNotFoundError: ridelab needs numpy" in p.stderr, p.stderr
    assert "/usr/bin/python3" in p.stderr


def test_an_extension_that_does_not_load_names_the_interpreter_it_was_built_for():
    p = _import_with("import sys; sys.modules['ridelab._ridelab'] = None")
    assert p.returncode != 0
    assert "is built for Debian's /usr/bin/python3 and does not load into" in p.stderr, p.stderr


def test_debians_interpreter_imports_it():
    p = _import_with("")
    assert p.returncode == 0, p.stderr
