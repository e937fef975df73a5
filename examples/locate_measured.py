#!/usr/bin/env python3
"""Locating a real acoustic-emission source with the hvi Python module.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/locate_measured.py [OUT_DIR]

writes OUT_DIR/locate_measured.png (default: the current directory) and prints the
picks and the location.

The record: a pencil-lead break (a Hsu-Nielsen source, the standard stand-in for an
impact) on a steel plate, recorded by a Vallen AMSY-6 at 5 MHz on four sensors at
the corners of a 450 mm square (data/recordings/vallen-steel-plate, from the
vallenae examples, MIT). The steps are those of `hvi locate --traces sample.tradb
--speed 5000`, one at a time, so that each intermediate result can be looked at:
read, pick, locate, plot.
"""

import pathlib
import sys

# Agg renders to files only: the example runs on a machine without a display (CI).
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hvi  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"
RECORD = DATA / "recordings" / "vallen-steel-plate" / "sample.tradb"


def main(out_dir):
    # 1. Read. A .tradb holds one transient record per channel, each starting at its
    # own trigger minus its pre-trigger, in ticks of a 10 MHz clock: at 5 MHz the
    # channels sit half a sample apart. read_traces puts them on one time grid (band-
    # limited interpolation, so the picks stay sub-sample exact) and keeps each
    # channel's trigger time, which tells the picker where the noise ends. It reads
    # exactly what `hvi pick` reads: a CSV, an HDF5 file or a simulation's gauges.h5
    # would do as well.
    traces = hvi.read_traces(RECORD)
    print(traces)

    # The sensor positions live in the VisualAE setup beside the record (.vaex,
    # metres); read_sensors(RECORD) would find it by itself, as the command does.
    sensors = hvi.read_sensors(RECORD.with_suffix(".vaex"))

    # 2. Pick. A measured record has noise, so the default picker suits it: the
    # first crossing of 15 noise RMS (a hardware-style hit threshold), timed where
    # its lobe reaches half its peak (constant-fraction timing does not depend on
    # the channel's gain). The S0 screening keeps only the first packet, as locate
    # does. pick_traces returns the columns of the arrivals CSV `hvi pick` writes.
    picks = hvi.pick_traces(traces, "threshold-cfd", screen_s0=True)
    first = np.nanmin(picks["arrival_s"])
    for i, t, q in zip(picks["id"], picks["arrival_s"], picks["quality"]):
        print(f"  {i}: {1e6 * (t - first):6.2f} us after the first pick, quality {q:.2f}")

    # 3. Locate. The plate speed is the setup's 5 km/s (steel S0 at low
    # frequency-thickness). With four sensors and the speed free there would be as
    # many unknowns (y, z, t0, v) as arrivals: an exact, possibly ambiguous fit, which
    # locate() would say in a warning. The error bars come from the covariance of the
    # fit; when the residuals are larger than the picks' stated uncertainty they are
    # inflated (and a warning says so), so they stay honest on real data.
    loc = hvi.locate(sensors, picks, speed=5000)
    print(f"  y = {1e3 * loc.y_m:.1f} +- {1e3 * loc.sigma_y_m:.1f} mm, "
          f"z = {1e3 * loc.z_m:.1f} +- {1e3 * loc.sigma_z_m:.1f} mm, "
          f"rms residual {1e6 * loc.rms_residual_s:.2f} us")

    # 4. Plot: the first arrivals on the left (each channel around its pick), the
    # delay-and-sum image in the middle (each sensor pair's hyperbola is a band, the
    # spot is where they cross), and on the right a zoom on the fitted spot with its
    # 2-sigma ellipse: millimetres on a 450 mm array, invisible at full scale.
    fig, (left, right, zoom) = plt.subplots(1, 3, figsize=(16, 5.2),
                                            gridspec_kw={"width_ratios": [1.2, 1, 1]})
    t_us = 1e6 * (traces.time_s - first)
    span = (t_us > -40) & (t_us < 120)
    for k, (i, t) in enumerate(zip(picks["id"], picks["arrival_s"])):
        # The S0 channel the picker saw (a single-face sensor: the trace itself),
        # scaled per channel: the gains and distances differ, the onsets are the point.
        x = traces[i][span]
        x = x - np.mean(x[:50])
        left.plot(t_us[span], k + 0.45 * x / np.max(np.abs(x)), lw=0.7)
        left.plot([1e6 * (t - first)] * 2, [k - 0.45, k + 0.45], "k--", lw=1)
    left.set_yticks(range(len(picks["id"])), picks["id"])
    left.set_xlabel("time after the first pick (us)")
    left.set_title("first arrivals (dashed: threshold-cfd picks)")

    r = loc.region
    extent_mm = 1e3 * np.array([r["y_min_m"], r["y_max_m"], r["z_min_m"], r["z_max_m"]])
    right.imshow(loc.image, origin="lower", extent=extent_mm, cmap="viridis", aspect="equal")
    right.plot(1e3 * sensors["y_m"], 1e3 * sensors["z_m"], "ws", ms=8, mec="k")
    for i, y, z in zip(sensors["id"], sensors["y_m"], sensors["z_m"]):
        right.annotate(i, (1e3 * y, 1e3 * z), xytext=(6, 6), textcoords="offset points",
                       color="w")
    right.plot(1e3 * loc.y_m, 1e3 * loc.z_m, "r+", ms=14, mew=2)
    right.set_xlabel("y (mm)")
    right.set_ylabel("z (mm)")
    right.set_title(f"delay-and-sum image at {loc.speed_m_s:.0f} m/s")

    # The 2-sigma ellipse of the (y, z) covariance: its axes are the eigenvectors,
    # its half-lengths twice the square roots of the eigenvalues.
    w, v = np.linalg.eigh(loc.covariance_m2)
    a = np.linspace(0, 2 * np.pi, 100)
    ellipse = v @ (2 * np.sqrt(np.maximum(w, 0))[:, None] * np.array([np.cos(a), np.sin(a)]))
    y_mm, z_mm = 1e3 * loc.y_m, 1e3 * loc.z_m
    zoom.imshow(loc.image, origin="lower", extent=extent_mm, cmap="viridis", aspect="equal")
    zoom.plot(y_mm + 1e3 * ellipse[0], z_mm + 1e3 * ellipse[1], "r-", lw=1.5, label="2 sigma")
    zoom.plot(y_mm, z_mm, "r+", ms=14, mew=2, label="hvi.locate")
    # Vallen's own least-squares location from its hardware hit times (README beside
    # the record): a check made by other software on the same event.
    zoom.plot(222, 366, "wx", ms=10, mew=2, label="Vallen hits, least squares")
    zoom.set_xlim(y_mm - 15, y_mm + 15)
    zoom.set_ylim(z_mm - 15, z_mm + 15)
    zoom.set_xlabel("y (mm)")
    zoom.set_title("the spot, +-15 mm")
    zoom.legend(loc="lower right", fontsize=8)
    fig.tight_layout()

    out = pathlib.Path(out_dir) / "locate_measured.png"
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    return loc


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
