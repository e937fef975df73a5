"""hvi.locate() against `hvi locate`: the dict equals location.json (every key and
number but the timings), on the bundled arrivals and on a measured Vallen record."""
import json
import math

import numpy as np
import pytest

import hvi

ARRIVALS = "arrivals/example.csv"
SENSORS = "arrivals/sensors.csv"
STEEL = "recordings/vallen-steel-plate/sample"
ARRAYS = ("image", "covariance_m2", "residuals_s", "arrivals")


def _location_json(hvi_cli, out, *args):
    hvi_cli("locate", *args, "--out", out)
    return json.loads((out / "location.json").read_text())


def _same(location, expected):
    """Every key of the module's dict is in location.json with the same value (timings
    aside); the command adds only its own stamps (version, command line, images)."""
    got = {k: v for k, v in location.items() if k not in ARRAYS}
    for d in (got, expected):
        d.pop("timing_s", None)
        d["profile"].pop("seconds", None)
    assert got == {k: expected[k] for k in got if k in expected}
    assert set(got) <= set(expected)
    assert len(got) >= 25


@pytest.mark.parametrize("speed", ["auto", "5300"])
def test_arrivals_csv_equals_the_command(hvi_cli, data, tmp_path, speed):
    expected = _location_json(hvi_cli, tmp_path / "o", "--sensors", data / SENSORS,
                              "--arrivals", data / ARRIVALS, "--speed", speed)
    loc = hvi.locate(data / SENSORS, data / ARRIVALS, speed=speed if speed == "auto" else 5300)
    _same(loc, expected)
    assert loc.speed_estimated == (speed == "auto")
    # The arrays beside the JSON keys.
    assert loc.covariance_m2[0, 0] == pytest.approx(loc.sigma_y_m ** 2)
    assert loc.covariance_m2[0, 1] == loc.cov_yz_m2
    assert list(loc.residuals_s) == [r["residual_s"] for r in loc.residuals]
    r = loc.region
    ny = round((r["y_max_m"] - r["y_min_m"]) / loc.pixel_m)
    nz = round((r["z_max_m"] - r["z_min_m"]) / loc.pixel_m)
    assert loc.image.shape == (nz, ny) and loc.image.max() <= 1.0


def test_columns_dicts_and_rows_give_the_same_location(data):
    ref = hvi.locate(data / SENSORS, data / ARRIVALS, speed=5300)
    s = hvi.read_sensors(data / SENSORS)
    a = hvi.read_arrivals(data / ARRIVALS)
    by_id = {i: (y, z) for i, y, z in zip(s["id"], s["y_m"], s["z_m"])}
    arrivals = {i: (t, q) for i, t, q in zip(a["id"], a["arrival_s"], a["quality"])}
    rows = [(i, y, z) for i, (y, z) in by_id.items()]
    for sensors, arr in ((s, a), (by_id, arrivals), (rows, (a["id"], a["arrival_s"])),
                         ((s["id"], s["y_m"], s["z_m"]), arrivals)):
        loc = hvi.locate(sensors, arr, speed=5300)
        assert (loc.y_m, loc.z_m, loc.sigma_y_m) == (ref.y_m, ref.z_m, ref.sigma_y_m)


def test_measured_record_equals_the_command(hvi_cli, data, tmp_path):
    expected = _location_json(hvi_cli, tmp_path / "v", "--traces", data / f"{STEEL}.tradb",
                              "--speed", "5000")
    traces = hvi.read_traces(data / f"{STEEL}.tradb")
    loc = hvi.locate(data / f"{STEEL}.vaex", traces=traces, speed=5000)
    _same(loc, expected)
    # The picks it located are those the command wrote beside location.json.
    lines = (tmp_path / "v" / "arrivals.csv").read_text().splitlines()[1:]
    for line, i, t in zip(lines, loc.arrivals["id"], loc.arrivals["arrival_s"]):
        assert line.split(",")[:2] == [i, "" if math.isnan(t) else f"{t:.10g}"]
    # A .tradb stands for the .vaex beside it.
    beside, vaex = hvi.read_sensors(data / f"{STEEL}.tradb"), hvi.read_sensors(data / f"{STEEL}.vaex")
    assert beside["id"] == vaex["id"] and list(beside["y_m"]) == list(vaex["y_m"])
    same = hvi.locate(data / f"{STEEL}.tradb", traces=data / f"{STEEL}.tradb", speed=5000)
    assert (same.y_m, same.z_m) == (loc.y_m, loc.z_m)


def test_bad_input_is_a_value_error_with_the_command_message(hvi_cli, data, tmp_path):
    bad = tmp_path / "a.csv"
    bad.write_text("id,arrival_s,quality\nP1,1e-5,1.5\n")
    expected = hvi_cli.error("locate", "--sensors", data / SENSORS, "--arrivals", bad, "--speed",
                             "5000", "--out", tmp_path / "o")
    with pytest.raises(ValueError) as e:
        hvi.locate(data / SENSORS, bad, speed=5000)
    assert str(e.value) == expected
    few = {"A": (0.0, 0.0), "B": (0.1, 0.0)}
    with pytest.raises(ValueError, match="only 2 usable sensor"):
        hvi.locate(few, {"A": 1e-5, "B": 2e-5}, speed=5000)
    with pytest.raises(ValueError, match="^speed: 'fast' is not a finite number$"):
        hvi.locate(data / SENSORS, data / ARRIVALS, speed="fast")
    with pytest.raises(ValueError, match="^region: needs y_min < y_max"):
        hvi.locate(data / SENSORS, data / ARRIVALS, speed=5000, region=(1, 0, 0, 1))
    with pytest.raises(ValueError, match="^fusion: expected 'sum' or 'product'"):
        hvi.locate(data / SENSORS, data / ARRIVALS, speed=5000, fusion="max")


@pytest.mark.parametrize("flag, name, value", [
    ("--pixel", "pixel_m", 2), ("--pixel", "pixel_m", 0), ("--sigma-t", "sigma_t_s", 0.01),
    ("--region", "region", (0, 30, 0, 1)), ("--region", "region", (1, 0, 0, 1)),
])
def test_option_bounds_are_the_commands(hvi_cli, data, tmp_path, flag, name, value):
    # One rule (locate/option_bounds.hpp): the messages differ in the names only.
    text = ",".join(map(str, value)) if isinstance(value, tuple) else str(value)
    expected = hvi_cli.error("locate", "--sensors", data / SENSORS, "--arrivals",
                             data / ARRIVALS, "--speed", "5000", flag, text, "--out",
                             tmp_path / "o")
    expected = expected.replace(flag + ":", name + ":").replace(f"got '{text}'", f"got {text}")
    for cli, py in (("YMIN", "y_min"), ("YMAX", "y_max"), ("ZMIN", "z_min"), ("ZMAX", "z_max")):
        expected = expected.replace(cli, py)
    with pytest.raises(ValueError) as e:
        hvi.locate(data / SENSORS, data / ARRIVALS, speed=5000, **{name: value})
    assert str(e.value) == expected


def test_warnings_are_issued(data):
    # Four sensors with the speed free: as many as unknowns, so the fit is exact and the
    # solution may be ambiguous; the command prints that as a warning.
    with pytest.warns(hvi.HviWarning):
        loc = hvi.locate(data / SENSORS, data / ARRIVALS, speed="auto")
    assert loc.warnings and np.isfinite(loc.y_m)
