"""Readers and writers: TraceSet from every TRACES format, round trips, errors."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import hvi


def test_csv_and_hdf5_traces_are_the_same(data):
    csv = hvi.read_traces(data / "traces/example/traces.csv")
    h5 = hvi.read_traces(str(data / "traces/example/traces.h5"))
    assert csv.ids == h5.ids and len(csv) == 12
    assert csv.dt_s == pytest.approx(1e-7) and csv.data.shape == (12, csv.n_samples)
    np.testing.assert_allclose(csv.data, h5.data, rtol=1e-5, atol=1e-12)
    np.testing.assert_allclose(csv.time_s[:3], csv.t0_s + np.arange(3) * csv.dt_s)
    assert "p1.top" in csv and "nope" not in csv
    with pytest.raises(KeyError):
        csv["nope"]


def test_vallen_record_and_its_sensors(data):
    steel = data / "recordings/vallen-steel-plate"
    traces = hvi.read_traces(steel / "sample.tradb")
    sensors = hvi.read_sensors(steel / "sample.vaex")
    assert set(sensors["id"]) >= set(traces.ids)
    # A record states its trigger (the end of its pre-trigger): the pickers' noise window.
    assert all(t is not None for t in traces.trigger_s.values())
    first = hvi.read_traces(steel / "sample.tradb", trai="1-2")
    assert len(first) <= 2
    with pytest.raises(ValueError, match="--trai"):
        hvi.read_traces(data / "traces/example/traces.csv", trai="1")


def test_round_trips(tmp_path):
    t = np.linspace(0, 1, 50)
    traces = hvi.TraceSet({"a": np.sin(t), "b": np.cos(t)}, dt_s=1e-6, t0_s=-1e-5,
                          trigger_s={"a": 2e-5})
    assert traces.trigger_s == {"a": 2e-5, "b": None}
    for name in ("t.csv", "t.h5"):
        hvi.write_traces(tmp_path / name, traces)
        back = hvi.read_traces(tmp_path / name)
        assert back.ids == ["a", "b"] and back.t0_s == pytest.approx(-1e-5)
        np.testing.assert_allclose(back.data, traces.data, rtol=1e-7)  # CSV: 8 digits
    hvi.write_sensors(tmp_path / "s.csv", {"x": (0.0, 0.1), "y": (0.2, 0.3)})
    assert (tmp_path / "s.csv").read_text() == "id,y_m,z_m\nx,0,0.1\ny,0.2,0.3\n"
    hvi.write_arrivals(tmp_path / "a.csv", {"x": 1.5e-5, "y": None})
    assert (tmp_path / "a.csv").read_text() == "id,arrival_s,quality\nx,1.5e-05,1.0000\ny,,0.0000\n"
    a = hvi.read_arrivals(tmp_path / "a.csv")
    assert a["id"] == ["x", "y"] and np.isnan(a["arrival_s"][1]) and a["quality"][1] == 0


def test_bad_traces_are_value_errors(tmp_path):
    with pytest.raises(ValueError, match="differ|samples"):
        hvi.TraceSet({"a": np.zeros(3), "b": np.zeros(4)}, dt_s=1e-6)
    with pytest.raises(ValueError, match="dt_s must be positive"):
        hvi.TraceSet({"a": np.zeros(3)}, dt_s=0.0)
    with pytest.raises(ValueError, match="cannot open file|no such"):
        hvi.read_traces(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,a\n0,1\n1e-6,x\n")
    with pytest.raises(ValueError, match=r"bad\.csv:3"):
        hvi.read_traces(bad)


def test_a_failed_write_is_an_os_error(tmp_path):
    # Past a file-size limit the write fails (EFBIG): hvi.WriteError, an OSError, and no
    # file under its final name. Python ignores SIGXFSZ, as the command does.
    script = textwrap.dedent(f"""
        import resource, numpy as np, hvi
        resource.setrlimit(resource.RLIMIT_FSIZE, (4096, 4096))
        t = hvi.TraceSet({{"a": np.arange(100000.0)}}, dt_s=1e-6)
        try:
            hvi.write_traces({str(tmp_path / "big.csv")!r}, t)
        except OSError as e:
            print(type(e).__name__, isinstance(e, hvi.WriteError), e)
    """)
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert p.stdout.startswith("WriteError True "), p.stdout + p.stderr
    assert "big.csv" in p.stdout
    assert not (tmp_path / "big.csv").exists()
