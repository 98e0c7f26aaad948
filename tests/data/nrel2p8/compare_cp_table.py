"""gale's Cp and Ct against a ROSCO rotor-performance table, relative differences.

Usage: python3 compare_cp_table.py TABLE.txt [TURBINE] [MIN_CP]
Evaluates `gale aeromap --static-polars --zero-end-loads` (the debug binary, target/debug/gale, run from the
repository root, or the binary in $GALE_BIN) at every table point with TSR 4-11, pitch -2..15 deg and reference Cp above
MIN_CP (default 0.2), and prints the mean and largest relative differences. TURBINE defaults
to nrel2p8, the built-in, which keeps the model's prebend; CCBlade's table has the blade
straight, so pass the turbine.toml of `gale import MODEL.fst --out S --ignore-prebend`. Made for tests/nrel2p8.rs; the table is ../shared/nrel2p8/NREL-2p8-127_Cp_Ct_Cq.txt.
"""
import os
import subprocess
import sys

import numpy as np

table = sys.argv[1]
turbine = sys.argv[2] if len(sys.argv) > 2 else "nrel2p8"
min_cp = float(sys.argv[3]) if len(sys.argv) > 3 else 0.2
txt = open(table).read().splitlines()


def vec(title):
    i = next(k for k, line in enumerate(txt) if title in line)
    return np.array([float(x) for x in txt[i + 1].split()])


pitch, tsr = vec("Pitch angle vector"), vec("TSR vector")


def mat(title):
    i = next(k for k, line in enumerate(txt) if line.startswith("#") and title in line)
    rows, j = [], i + 1
    while len(rows) < len(tsr):
        if txt[j].strip():
            rows.append([float(x) for x in txt[j].split()])
        j += 1
    return np.array(rows)


cp, ct = mat("Power coefficient"), mat("Thrust coefficient")
res = []
for i, t in enumerate(tsr):
    for j, p in enumerate(pitch):
        if 4 <= t <= 11 and -2 <= p <= 15 and cp[i, j] > min_cp:
            out = subprocess.run([os.environ.get("GALE_BIN", "./target/debug/gale"), "aeromap", "--turbine", turbine, "--static-polars", "--zero-end-loads",
                                  "--tsr", f"{t}:{t}:1", f"--pitch={p}:{p}:1"],
                                 capture_output=True, text=True, check=True).stdout
            row = out.splitlines()[1].split(",")
            res.append((t, p, float(row[2]) / cp[i, j] - 1, float(row[3]) / ct[i, j] - 1))
r = np.array(res)
for name, c in [("Cp", 2), ("Ct", 3)]:
    k = np.argmax(np.abs(r[:, c]))
    print(f"{len(r)} points, reference Cp > {min_cp}: {name} mean |rel. diff| {np.abs(r[:, c]).mean():.4f}, "
          f"largest {r[k, c]:+.4f} at TSR {r[k, 0]} pitch {r[k, 1]} deg")
