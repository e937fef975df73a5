"""Pickers, mode split and scalogram on NumPy traces; pick_traces against `hvi pick`."""
import math

import numpy as np
import pytest

import hvi
from conftest import read_csv

EXAMPLE = "traces/example/traces.csv"
STEEL = "recordings/vallen-steel-plate/sample.tradb"


def _compare_with_command(hvi_cli, tmp_path, traces, method, *flags, **options):
    out = tmp_path / f"{method}.csv"
    hvi_cli("pick", traces, "--method", method, *flags, "--out", out)
    got = hvi.pick_traces(traces, method, **options)
    header, rows = read_csv(out)
    assert header == ["id", "arrival_s", "quality"]
    assert [r[0] for r in rows] == got["id"]
    for r, t, q in zip(rows, got["arrival_s"], got["quality"]):
        assert r[1] == ("" if math.isnan(t) else f"{t:.10g}"), (method, r)
        assert r[2] == f"{q:.4f}", (method, r)
    return got


@pytest.mark.parametrize("method", hvi.pick_methods())
def test_every_method_equals_the_command_on_the_example_traces(hvi_cli, data, tmp_path, method):
    got = _compare_with_command(hvi_cli, tmp_path, data / EXAMPLE, method)
    assert np.isfinite(got["arrival_s"]).sum() >= 4


@pytest.mark.parametrize("method", ["threshold-cfd", "aic"])
def test_measured_record_with_band_and_screening_equals_the_command(hvi_cli, data, tmp_path,
                                                                    method):
    _compare_with_command(hvi_cli, tmp_path, data / STEEL, method, "--band", "50e3,800e3",
                          "--screen-s0", band_hz=(50e3, 800e3), screen_s0=True)


def test_one_trace_pick_equals_the_trace_set_pick(data):
    traces = hvi.read_traces(data / EXAMPLE)
    channels = hvi.first_arrival_channels(traces)  # the S0 halves the pickers see
    picks = hvi.pick_traces(traces, "threshold-aic")
    for k, gauge in enumerate(channels):
        p = hvi.pick(channels[gauge], channels.dt_s, "threshold-aic", t0_s=channels.t0_s)
        assert picks["id"][k] == gauge
        assert (p.arrival_s is None) == math.isnan(picks["arrival_s"][k])
        if p.arrival_s is not None:
            assert p.arrival_s == picks["arrival_s"][k]
            assert p.quality == picks["quality"][k]


def test_pick_of_a_synthetic_onset():
    dt = 1e-7
    t = np.arange(4000) * dt
    rng = np.random.default_rng(1)
    onset = 150e-6
    x = 1e-3 * rng.standard_normal(t.size)
    x += np.where(t > onset, np.sin(2 * np.pi * 300e3 * (t - onset)) * np.exp(-(t - onset) / 20e-6),
                  0.0)
    for method in hvi.pick_methods():
        p = hvi.pick(x, dt, method)
        assert p.arrival_s == pytest.approx(onset, abs=1.5e-6), method
        assert 0 < p.quality <= 1
    # A dead (constant) channel has no time and quality 0.
    assert hvi.pick(np.ones(1000), dt) == (None, 0.0)


def test_pick_bad_input():
    x = np.zeros(100)
    x[3] = np.nan
    with pytest.raises(ValueError, match=r"^pick: sample 3 of the trace is not finite \(nan\)$"):
        hvi.pick(x, 1e-7)
    with pytest.raises(ValueError, match="unknown pick method 'fancy'"):
        hvi.pick(np.zeros(100), 1e-7, "fancy")
    with pytest.raises(ValueError, match="^lta_s: must exceed sta_s$"):
        hvi.pick(np.zeros(100), 1e-7, sta_s=1e-5, lta_s=1e-6)
    with pytest.raises(ValueError, match="band_hz"):
        hvi.pick(np.zeros(100), 1e-7, band_hz=(2e5, 1e5))
    with pytest.raises(ValueError, match="x: expected a 1-D array"):
        hvi.pick(np.zeros((10, 10)), 1e-7)
    with pytest.raises(TypeError, match="unknown pick option"):
        hvi.pick(np.zeros(100), 1e-7, stalta=3)


def test_split_modes(data):
    rng = np.random.default_rng(2)
    top, bottom = rng.standard_normal(64), rng.standard_normal(64)
    s0, a0 = hvi.split_modes(top, bottom)
    np.testing.assert_array_equal(s0, 0.5 * (top + bottom))
    np.testing.assert_array_equal(a0, 0.5 * (top - bottom))
    traces = hvi.read_traces(data / EXAMPLE)
    pairs = hvi.split_modes(traces)
    assert list(pairs) == ["p1", "p2", "p3", "p4", "p5", "p6"]
    s0, a0 = pairs["p2"]
    np.testing.assert_array_equal(s0, 0.5 * (traces["p2.top"] + traces["p2.bottom"]))
    np.testing.assert_array_equal(hvi.first_arrival_channels(traces)["p2"], s0)
    with pytest.raises(ValueError, match="differ in length"):
        hvi.split_modes(np.zeros(10), np.zeros(11))


def test_scalogram_of_a_tone():
    dt = 1e-7
    n = 4096
    t = np.arange(n) * dt
    f0, amplitude = 250e3, 2.5
    s = hvi.scalogram(amplitude * np.cos(2 * np.pi * f0 * t), dt, 100e3, 600e3, n_freq=81,
                      log_spacing=False, t0_s=1e-3)
    assert s.magnitude.shape == (81, n) and s.f_hz.shape == (81,)
    assert s.f_hz[0] == pytest.approx(100e3) and s.f_hz[-1] == pytest.approx(600e3)
    np.testing.assert_allclose(s.time_s[:2], [1e-3, 1e-3 + dt])
    np.testing.assert_array_equal(s.f_hz, hvi.morlet_frequencies(100e3, 600e3, 81, False))
    row = int(np.argmin(np.abs(s.f_hz - f0)))
    inside = s.reliable[row]
    assert inside.any() and not inside.all()  # the cone of influence covers the edges
    # Away from the edges a tone of amplitude A reads A (the normalisation); inside the
    # cone the truncated wavelet reads less.
    assert s.magnitude[row, n // 4:3 * n // 4] == pytest.approx(amplitude, rel=1e-6)
    assert s.magnitude[row, 0] < 0.8 * amplitude
    # The ridge is at the tone's frequency.
    assert s.f_hz[np.argmax(s.magnitude[:, n // 2])] == pytest.approx(f0, rel=0.02)
    # Default band: 10 kHz to 0.45 of the sampling rate (at most 2 MHz).
    d = hvi.scalogram(np.cos(2 * np.pi * f0 * t), 1e-6, n_freq=20)
    assert d.f_hz[0] == pytest.approx(10e3) and d.f_hz[-1] == pytest.approx(450e3)
    with pytest.raises(ValueError, match="f_max_hz"):
        hvi.scalogram(np.zeros(100), 1e-6, 1e3, 1e6)
