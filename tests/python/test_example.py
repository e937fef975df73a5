"""examples/locate_measured.py keeps working: it runs, writes its PNG, and what it
prints is the location `hvi locate --traces sample.tradb --speed 5000` finds."""
import json
import os
import re
import subprocess
import sys

import pathlib

import matplotlib.image

import hvi


def test_locate_measured_example(hvi_cli, root, data, tmp_path):
    # The example imports the hvi package these tests import (cwd is tmp_path).
    package = str(pathlib.Path(hvi.__file__).resolve().parents[1])
    env = dict(os.environ, MPLBACKEND="Agg",
               PYTHONPATH=os.pathsep.join([package, os.environ.get("PYTHONPATH", "")]))
    p = subprocess.run([sys.executable, str(root / "examples" / "locate_measured.py"),
                        str(tmp_path)], capture_output=True, text=True, cwd=tmp_path, env=env,
                       timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    png = tmp_path / "locate_measured.png"
    image = matplotlib.image.imread(png)
    assert image.shape[0] > 400 and image.shape[1] > 1000
    hvi_cli("locate", "--traces", data / "recordings/vallen-steel-plate/sample.tradb", "--speed",
            "5000", "--out", tmp_path / "cli")
    cli = json.loads((tmp_path / "cli" / "location.json").read_text())
    m = re.search(r"y = (\S+) \+- (\S+) mm, z = (\S+) \+- (\S+) mm", p.stdout)
    assert m, p.stdout
    assert m.groups() == tuple(f"{1e3 * cli[k]:.1f}"
                               for k in ("y_m", "sigma_y_m", "z_m", "sigma_z_m"))
