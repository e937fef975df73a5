"""Shared fixtures of the hvi Python tests (ctest label `python`).

ctest runs `/usr/bin/python3 -m pytest tests/python -q` with PYTHONPATH set to the
build tree's python/ directory (the hvi package) and HVI_EXE to the hvi command
built beside it: the tests compare the module with the command on bundled data.
"""
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / "data"

# `python3 -m pytest tests/python` from the source tree after the README's build
# finds the package in build/release/python (or $HVI_BUILD_DIR/python) without
# PYTHONPATH; ctest sets PYTHONPATH to its own build tree, which wins.
_BUILD = pathlib.Path(os.environ.get("HVI_BUILD_DIR", ROOT / "build" / "release"))
if not os.environ.get("PYTHONPATH") and (_BUILD / "python" / "hvi").is_dir():
    sys.path.insert(0, str(_BUILD / "python"))
    os.environ["PYTHONPATH"] = str(_BUILD / "python")  # for the tests' child interpreters


def _exe():
    exe = os.environ.get("HVI_EXE")
    if exe:
        return exe
    guess = _BUILD / "bin" / "hvi"
    return str(guess) if guess.exists() else None


@pytest.fixture(scope="session")
def data():
    return DATA


@pytest.fixture(scope="session")
def root():
    return ROOT


class Cli:
    """Runs the hvi command; returns (exit code, stdout, stderr)."""

    def __init__(self, exe):
        self.exe = exe

    def __call__(self, *args, check=True):
        p = subprocess.run([self.exe, *map(str, args)], capture_output=True, text=True,
                           cwd=ROOT, timeout=600)
        if check and p.returncode != 0:
            raise AssertionError(f"hvi {' '.join(map(str, args))} exited {p.returncode}:\n"
                                 f"{p.stderr}")
        return p.returncode, p.stdout, p.stderr

    def error(self, *args):
        """The one-line message of a bad-input run (exit 2), without "hvi: error: "."""
        code, _, err = self(*args, check=False)
        assert code == 2, err
        line = err.strip().splitlines()[-1]
        assert line.startswith("hvi: error: "), line
        return line[len("hvi: error: "):]


@pytest.fixture(scope="session")
def hvi_cli():
    exe = _exe()
    if not exe or not os.path.exists(exe):
        pytest.fail("set HVI_EXE to the hvi command (ctest does)")
    return Cli(exe)


def read_csv(path):
    """A CSV as (header, rows of strings)."""
    lines = pathlib.Path(path).read_text().splitlines()
    return lines[0].split(","), [line.split(",") for line in lines[1:]]


def g10(x):
    """A number as the command prints it ({:.10g})."""
    return f"{x:.10g}"
