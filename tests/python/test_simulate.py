"""hvi.simulate() against `hvi simulate` on a cut-down pencil-lead break (FE only,
100 x 100 mm plate, 10 us: about a second), and the scene checks of the loader."""
import json
import math
import re
import signal
import subprocess
import sys
import textwrap
import time
import tomllib

import numpy as np
import pytest

import hvi
from conftest import read_csv

# What differs between two runs of one scene: timings, and how the scene was given
# (a dict here, a deck file and --set overrides there).
TIMINGS = ("cpu_s", "wall_s", "timing_s", "particle_steps_per_s", "element_steps_per_s",
           "hvi_version", "command_line", "overrides", "scene_file")
SETS = ["target.size_y_m=0.1", "target.size_z_m=0.1", "impact.y_m=0.01", "impact.z_m=-0.005",
        "time.end_s=10e-6",
        'sensors=[{id="A",y_m=0.03,z_m=0.0},{id="B",y_m=-0.03,z_m=0.02},'
        '{id="C",y_m=0.0,z_m=-0.035}]']


def tiny_scene(data):
    """The pencil-lead-break deck as a dict, edited as SETS edits it."""
    with open(data / "scenes/pencil-lead-break.toml", "rb") as f:
        scene = tomllib.load(f)
    scene["target"].update(size_y_m=0.1, size_z_m=0.1)
    scene["impact"] = {"y_m": 0.01, "z_m": -0.005}
    scene["time"]["end_s"] = 10e-6
    scene["sensors"] = [{"id": "A", "y_m": 0.03, "z_m": 0.0},
                        {"id": "B", "y_m": -0.03, "z_m": 0.02},
                        {"id": "C", "y_m": 0.0, "z_m": -0.035}]
    return scene


@pytest.fixture(scope="module")
def command_run(hvi_cli, data, tmp_path_factory):
    out = tmp_path_factory.mktemp("sim") / "cli"
    args = [a for s in SETS for a in ("--set", s)]
    hvi_cli("simulate", data / "scenes/pencil-lead-break.toml", *args, "--threads", "1",
            "--quiet", "--out", out)
    return out


def test_dict_scene_equals_the_command(command_run, data, tmp_path):
    sim = hvi.simulate(tiny_scene(data), threads=1, out_dir=tmp_path / "py")
    # The files it wrote are the command's.
    for name in ("traces.csv", "sensors.csv"):
        assert (tmp_path / "py" / name).read_text() == (command_run / name).read_text(), name
    expected = json.loads((command_run / "summary.json").read_text())
    got = dict(sim.summary)
    for d in (expected, got):
        for k in TIMINGS:
            d.pop(k, None)
    # Every key the module returns, with the command's value (the command adds stamps).
    assert got == {k: expected[k] for k in got if k in expected}
    assert set(got) <= set(expected) and len(got) >= 12
    # The arrays are the numbers of traces.csv.
    header, rows = read_csv(command_run / "traces.csv")
    assert header[1:] == list(sim.traces) == sim.trace_set.ids
    assert len(rows) == len(sim.time_s) == sim.trace_set.n_samples
    for k in (0, len(rows) // 2, len(rows) - 1):
        assert rows[k][0] == f"{sim.time_s[k]:.10g}"
        assert rows[k][1:] == [f"{sim.traces[i][k]:.8g}" for i in header[1:]]
    assert sim.sensors["id"] == ["A", "B", "C"]


def test_traces_shape_finite_and_usable(data):
    scene = tiny_scene(data)
    sim = hvi.simulate(scene, set=["time.end_s=8e-6"])
    n = len(sim.time_s)
    assert sim.summary["end_time_s"] == pytest.approx(8e-6, rel=0.02)
    assert n == pytest.approx(8e-6 * scene["time"]["gauge_rate_hz"], abs=2)
    assert set(sim.traces) == {f"{i}.{f}" for i in "ABC" for f in ("top", "bottom")}
    for x in sim.traces.values():
        assert x.shape == (n,) and np.all(np.isfinite(x))
        assert np.abs(x).max() > 0
    assert sim.strains["A"]["top"]["eps_path"].shape == (n,)
    # The traces feed the pickers as a TraceSet: S0 reaches A (21 mm) first, at ~5400 m/s.
    picks = hvi.pick_traces(sim.trace_set)
    assert picks["id"] == ["A", "B", "C"]
    assert np.all(np.isfinite(picks["arrival_s"]))
    assert np.argmin(picks["arrival_s"]) == 0


def test_path_scene_with_overrides(data):
    sim = hvi.simulate(data / "scenes/pencil-lead-break.toml", set=SETS + ["time.end_s=3e-6"])
    assert sim.summary["scene"] == "pencil-lead-break"
    assert sim.trace_set.ids == ["A.top", "A.bottom", "B.top", "B.bottom", "C.top", "C.bottom"]


def test_bad_scenes_are_value_errors_with_the_command_message(hvi_cli, data, tmp_path):
    scene = tiny_scene(data)
    scene["time"]["cfl"] = 7.0
    deck = tmp_path / "bad.toml"
    deck.write_text(hvi.scene_toml(scene))
    message = hvi_cli.error("simulate", deck, "--out", tmp_path / "o")
    expected = re.sub(r"^" + re.escape(str(deck)) + r"(:\d+)?: ", "scene: ", message)
    with pytest.raises(ValueError) as e:
        hvi.simulate(scene)
    assert str(e.value) == expected
    assert "time.cfl" in expected
    with pytest.raises(ValueError, match=r"^scene: unknown key 'projectile.colour'"):
        hvi.simulate({"projectile": {"colour": "red"}})
    with pytest.raises(ValueError, match=r"^scene: time.end_s: a NoneType is not a TOML value"):
        hvi.simulate({"time": {"end_s": None}})
    with pytest.raises(ValueError, match=r"^--set time.end_s"):
        hvi.simulate(tiny_scene(data), set=["time.end_s=soon"])
    big = tiny_scene(data)
    big["resolution"]["fe_size_m"] = 1e-5
    with pytest.raises(ValueError, match="scene"):
        hvi.simulate(big)  # beyond the work bounds, refused before any work


def test_ctrl_c_stops_the_run_and_gives_python_its_handler_back(data):
    script = textwrap.dedent(f"""
        import signal, sys, time, hvi
        print("ready", flush=True)
        t = time.time()
        try:
            hvi.simulate({str(data / "scenes/pencil-lead-break.toml")!r}, set=["time.end_s=1e-3"],
                         threads=1, force=True)
            print("finished")
        except KeyboardInterrupt as e:
            print("interrupted", round(time.time() - t, 1), e)
        print("handler", signal.getsignal(signal.SIGINT) is signal.default_int_handler)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(1.5)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert "interrupted" in out, out + err
    assert "hvi.simulate interrupted at t =" in out
    assert "handler True" in out
