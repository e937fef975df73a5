#!/usr/bin/env python3
"""Digest of a `hvi simulate` output directory, for bit-identical comparisons of two builds.

Prints one line per compared item: summary.json with its run-dependent keys removed (timings,
rates, version, command line), then every dataset and attribute of gauges.h5 as a SHA-256 of
its raw bytes. Two runs of the same physics give the same digest; scripts/compare_scenes.sh
runs every bundled scene through two binaries and diffs the digests.

Usage: scene_digest.py OUT_DIR
"""
import hashlib
import json
import sys
from pathlib import Path

import h5py
import numpy as np

# Keys of summary.json that measure the run, not the result.
RUN_DEPENDENT = {"command_line", "cpu_s", "wall_s", "timing_s", "hvi_version",
                 "element_steps_per_s", "particle_steps_per_s", "scene_file"}


def digest_summary(path: Path) -> list[str]:
    summary = json.loads(path.read_text())
    kept = {k: v for k, v in summary.items() if k not in RUN_DEPENDENT}
    return [f"summary.json {k} {json.dumps(kept[k], sort_keys=True)}" for k in sorted(kept)]


def digest_attrs(name: str, attrs) -> list[str]:
    lines = []
    for key in sorted(attrs.keys()):
        value = attrs[key]
        if isinstance(value, bytes):
            value = value.decode(errors="replace")
        if key in ("hvi_version", "command_line"):
            continue
        text = repr(np.asarray(value).tolist()) if not isinstance(value, str) else value
        lines.append(f"gauges.h5 {name}@{key} {text}")
    return lines


def digest_gauges(path: Path) -> list[str]:
    lines: list[str] = []
    with h5py.File(path, "r") as h5:
        lines += digest_attrs("/", h5.attrs)

        def visit(name, obj):
            lines.extend(digest_attrs(name, obj.attrs))
            if isinstance(obj, h5py.Dataset):
                data = np.ascontiguousarray(obj[()])
                sha = hashlib.sha256(data.tobytes()).hexdigest()
                lines.append(f"gauges.h5 {name} {data.dtype} {data.shape} {sha}")

        h5.visititems(visit)
    return lines


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    out = Path(sys.argv[1])
    lines = digest_summary(out / "summary.json")
    if (out / "gauges.h5").exists():
        lines += digest_gauges(out / "gauges.h5")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
