"""hvi.dispersion() against `hvi dispersion`: the same curves, to the printed digits."""
import numpy as np
import pytest

import hvi
from conftest import g10, read_csv


def test_material_curves_equal_the_command_csv(hvi_cli, tmp_path):
    out = tmp_path / "c.csv"
    hvi_cli("dispersion", "--material", "al2024", "--thickness", "0.002", "--fmax", "2e6",
            "--points", "120", "--out", out)
    curves = hvi.dispersion("al2024", thickness_m=0.002, f_max_hz=2e6, points=120)
    assert curves.to_csv() == out.read_text()
    header, rows = read_csv(out)
    assert header == ["f_hz", "mode", "phase_m_s", "group_m_s"]
    assert len(curves) == len(rows)
    assert [r[1] for r in rows] == list(curves.mode)
    for col, values in ((0, curves.f_hz), (2, curves.phase_m_s), (3, curves.group_m_s)):
        assert [r[col] for r in rows] == [g10(v) for v in values]


def test_bulk_speeds_and_mode_list_equal_the_command(hvi_cli, tmp_path):
    out = tmp_path / "c.csv"
    hvi_cli("dispersion", "--cl", "6300", "--ct", "3100", "--thickness", "0.003", "--fmin",
            "5e4", "--fmax", "1.5e6", "--points", "60", "--modes", "A0,S0,A1", "--out", out)
    curves = hvi.dispersion(cl_m_s=6300, ct_m_s=3100, thickness_m=0.003, f_min_hz=5e4,
                            f_max_hz=1.5e6, points=60, modes=["A0", "S0", "A1"])
    assert curves.to_csv() == out.read_text()
    assert curves.modes == ["A0", "S0", "A1"]


def test_curve_and_interpolation():
    curves = hvi.dispersion("al2024", thickness_m=0.002, f_max_hz=1e6, points=50,
                            modes=["S0", "A0"])
    f, cp, cg = curves.curve("S0")
    assert f.shape == cp.shape == cg.shape == (50,)
    # On a sample the interpolation returns the sample.
    assert curves.group_velocity("S0", f[10]) == pytest.approx(cg[10], rel=1e-12)
    v = curves.phase_velocity("A0", np.array([[2e5, 4e5], [6e5, 8e5]]))
    assert v.shape == (2, 2) and np.all(np.isfinite(v))
    # S0 starts at the plate speed.
    m = hvi.material("al2024")
    assert cp[0] == pytest.approx(hvi.plate_speed(m["cl_m_s"], m["ct_m_s"]), rel=1e-3)
    assert np.isnan(curves.group_velocity("S0", 5e6))  # outside the band


def test_bad_input_is_a_value_error_with_the_command_message(hvi_cli, tmp_path):
    expected = hvi_cli.error("dispersion", "--material", "unobtainium", "--thickness", "0.002",
                             "--out", tmp_path / "c.csv")
    with pytest.raises(ValueError) as e:
        hvi.dispersion("unobtainium", thickness_m=0.002)
    assert str(e.value) == expected
    assert isinstance(e.value, hvi.InputError)
    with pytest.raises(ValueError, match="thickness_m: a thin plate is at most 0.1 m"):
        hvi.dispersion("al2024", thickness_m=2.0)
    with pytest.raises(ValueError, match="f_max_hz: f_max x thickness"):
        hvi.dispersion("al2024", thickness_m=0.05, f_max_hz=1e7)
    with pytest.raises(ValueError, match="modes: "):
        hvi.dispersion("al2024", thickness_m=0.002, modes=["S0", "X7"])


# The module's names for the command's options: both check a request with the one
# rule of dsp/dispersion_request.hpp, so the messages differ in the names only.
CLI_NAMES = {"--material": "material", "--thickness": "thickness_m", "--fmin": "f_min_hz",
             "--fmax": "f_max_hz", "--points": "points", "--cl": "cl_m_s", "--ct": "ct_m_s",
             "--force": "force=True"}


@pytest.mark.parametrize("args", [
    {"material": "al2024", "thickness_m": 0.002, "points": 300000},
    {"material": "al2024", "thickness_m": 0.002, "f_max_hz": 1e12},
    {"material": "al2024", "thickness_m": 0.002, "f_min_hz": 1e6, "f_max_hz": 1e5},
    {"material": "al2024", "thickness_m": 1e-9},
    {"material": "al2024", "thickness_m": -1.0},
    {"cl_m_s": 6531, "ct_m_s": 10, "thickness_m": 0.002},
    {"cl_m_s": 6531, "ct_m_s": 100, "thickness_m": 0.002},
    {"cl_m_s": 6531, "ct_m_s": 6000, "thickness_m": 0.002},
    {"cl_m_s": 6531, "thickness_m": 0.002},
])
def test_bounds_and_messages_are_the_commands(hvi_cli, tmp_path, args):
    flags = {v: k for k, v in CLI_NAMES.items()}
    cli = [x for k, v in args.items() for x in (flags.get(k, "--" + k), v)]
    expected = hvi_cli.error("dispersion", *cli, "--out", tmp_path / "c.csv")
    for flag, name in CLI_NAMES.items():
        expected = expected.replace(flag, name)
    material = args.pop("material", None)
    with pytest.raises(ValueError) as e:
        hvi.dispersion(material, **args)
    assert str(e.value) == expected
