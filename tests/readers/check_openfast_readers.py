#!/usr/bin/env python3
"""Reads gale's OpenFAST-format files with the readers OpenFAST users use, and compares every
value with gale's own numbers.

Run by tests/openfast_readers.rs, which writes into DIR:
  sim.csv, sim.out, sim.outb   one `gale simulate` case in three formats (the same numbers)
  sweep/timeseries/*.{csv,out,outb}   a `gale run` case written in the three formats
  fatigue_<fmt>.csv            `gale fatigue` of each file (m = 10 and 4)
  wind.bts, wind_gale.csv      a `gale wind` field, and every grid value as gale reads it

Checks:
  - openfast_io's FASTOutputFile and pCrunch's reader take the names, units and shape of
    gale's .out and .outb as those of gale's CSV;
  - .out values equal the CSV's (both are the same f32 printed to 8 significant digits);
  - .outb values are within the file's int16 quantisation of the CSV's: half a step of the
    channel's range / 65,535, plus the rounding of the f32 offset OpenFAST's format stores;
  - gale's DELs equal those of the `rainflow` package on the same samples (relative 1e-9);
  - openfast_io's TurbSimFile reads every grid value of gale's .bts as gale does (1e-6 m/s).

Exit status 0 when all hold; 1 with the failures listed otherwise; 2 where a reader is
missing (a missing tool is a failure, never a skip).
"""

import sys
from pathlib import Path

try:
    import numpy as np
    import pandas as pd
    import rainflow
    from openfast_io.FAST_output_reader import FASTOutputFile
    from openfast_io.turbsim_file import TurbSimFile
    from pCrunch.openfast_readers import read as pcrunch_read
except ImportError as e:  # pragma: no cover - the point is to fail loudly
    print(f"missing reader: {e}; install with `pip install openfast-io pCrunch rainflow`")
    sys.exit(2)

FAILURES = []


def fail(msg):
    FAILURES.append(msg)
    print("FAIL", msg)


def units_of(values):
    return [u.strip() for u in values]


def outb_tolerance(col):
    """Largest error of OpenFAST's int16 packing of `col` (channel units)."""
    lo, hi = float(np.min(col)), float(np.max(col))
    if hi <= lo:
        return 0.0
    scale = np.float32(65535.0 / (hi - lo))
    offset = np.float32(-32768.0 - float(scale) * lo)
    counts = 0.5 + float(np.spacing(np.abs(offset)))
    return counts / float(scale) + 1e-6 * max(abs(lo), abs(hi))


def compare_series(path, csv, gale_units):
    kind = path.suffix
    of = FASTOutputFile(str(path))
    names = of.info["attribute_names"]
    units = units_of(of.info["attribute_units"])
    if names != list(csv.columns):
        fail(f"{path}: openfast_io names {names[:5]}... differ from the CSV's {list(csv.columns)[:5]}...")
        return
    if units != gale_units:
        fail(f"{path}: openfast_io units {units[:5]}... differ from gale's {gale_units[:5]}...")
    if of.data.shape != csv.shape:
        fail(f"{path}: openfast_io shape {of.data.shape} differs from the CSV's {csv.shape}")
        return
    pc = pcrunch_read(str(path))
    if [c.strip() for c in pc.channels] != names:
        fail(f"{path}: pCrunch names {pc.channels[:5]}... differ")
    if units_of(pc.units) != gale_units:
        fail(f"{path}: pCrunch units {pc.units[:5]}... differ from gale's")
    if pc.data.shape != csv.shape:
        fail(f"{path}: pCrunch shape {pc.data.shape} differs from {csv.shape}")
        return
    worst = 0.0
    for i, name in enumerate(names):
        want = csv[name].to_numpy()
        tol = 0.0 if kind == ".out" else outb_tolerance(want)
        if name == "Time":
            tol = 1e-9 * max(1.0, float(np.max(np.abs(want))))
        for reader, got in (("openfast_io", of.data[:, i]), ("pCrunch", pc.data[:, i])):
            # pCrunch unpacks .outb in float32: allow its rounding on top.
            extra = 1e-6 * float(np.max(np.abs(want))) if (reader == "pCrunch" and kind == ".outb") else 0.0
            err = float(np.max(np.abs(got - want)))
            worst = max(worst, err / max(tol + extra, 1e-300) if tol + extra > 0 else (0.0 if err == 0 else np.inf))
            if err > tol + extra:
                fail(f"{path}: {reader} {name} differs from the CSV by {err:.3e} (allowed {tol + extra:.3e})")
    print(f"ok   {path.name}: openfast_io and pCrunch read {len(names)} channels x {csv.shape[0]} samples"
          f" (worst error / allowed = {worst:.3f})")
    return of


def rainflow_del(x, m, n_eq):
    total = sum(count * rng ** m for rng, count in rainflow.count_cycles(x))
    return (total / n_eq) ** (1.0 / m)


def compare_dels(fatigue_csv, of):
    g = pd.read_csv(fatigue_csv)
    names = of.info["attribute_names"]
    checked = 0
    for _, row in g.iterrows():
        x = of.data[:, names.index(row["channel"])]
        ref = rainflow_del(x, row["m"], row["n_eq"])
        rel = abs(row["del"] - ref) / max(abs(ref), 1e-300)
        if rel > 1e-9:
            fail(f"{fatigue_csv}: {row['channel']} m={row['m']}: gale DEL {row['del']!r}, rainflow {ref!r} (relative {rel:.2e})")
        checked += 1
    print(f"ok   {fatigue_csv.name}: {checked} DELs equal the rainflow package's")


def compare_bts(bts, gale_csv):
    ts = TurbSimFile(str(bts))
    g = pd.read_csv(gale_csv)
    u = ts["u"]  # (component, time, y, z)
    got = u[:, g["it"].to_numpy(), g["iy"].to_numpy(), g["iz"].to_numpy()]
    want = g[["u", "v", "w"]].to_numpy().T
    err = float(np.max(np.abs(got - want)))
    if got.shape != want.shape or err > 1e-6:
        fail(f"{bts}: TurbSimFile values differ from gale's by {err:.3e} m/s")
    if u.shape[1] != g["it"].max() + 1:
        fail(f"{bts}: TurbSimFile has {u.shape[1]} time steps, gale {g['it'].max() + 1}")
    print(f"ok   {bts.name}: TurbSimFile reads {want.size} values as gale does (largest difference {err:.2e} m/s),"
          f" grid {u.shape[2]}x{u.shape[3]}, dt {ts['dt']:.3f} s, uRef {ts['uRef']:.2f} m/s at zRef {ts['zRef']:.1f} m")


def main(d):
    d = Path(d)
    units = pd.read_csv(d / "units.csv", header=None).iloc[0].tolist()
    units = [str(u) for u in units]
    csv = pd.read_csv(d / "sim.csv")
    of = {}
    for kind in ("out", "outb"):
        of[kind] = compare_series(d / f"sim.{kind}", csv, units)
    for ts_csv in sorted((d / "sweep" / "timeseries").glob("*.csv")):
        sweep = pd.read_csv(ts_csv)
        for kind in ("out", "outb"):
            compare_series(ts_csv.with_suffix("." + kind), sweep, units)
    csv_reader = FASTOutputFile(str(d / "sim.out"))
    compare_dels(d / "fatigue_out.csv", csv_reader)
    if of["outb"] is not None:
        compare_dels(d / "fatigue_outb.csv", of["outb"])
    compare_bts(d / "wind.bts", d / "wind_gale.csv")
    if FAILURES:
        print(f"{len(FAILURES)} checks failed")
        return 1
    print("every reader agrees with gale")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
