"""Means of OpenFAST's flexible steady-state runs, written as a reference table for gale.

Usage: python3 steady_table.py RUN_DIR OUT_CSV [TMAX]  (TMAX: skip runs that ended earlier)
RUN_DIR holds w<wind>.out (OpenFAST text output) for each wind speed, made by run_steady.sh; the
mean of each channel is taken over the whole revolutions within the last AVERAGE_S seconds of
each run (blade 1 passing azimuth 0). Needs openfast_io.
"""
import sys, glob, os, re
from openfast_io.FAST_output_reader import FASTOutputFile

AVERAGE_S = 60.0
CHANNELS = ["Wind1VelX", "RotSpeed", "GenSpeed", "GenPwr", "GenTq", "BldPitch1", "RotThrust",
            "RtAeroFxh", "RtAeroMxh", "RtAeroCp", "RtAeroCt", "RtTSR", "RtVAvgxh", "LSShftTq",
            "RootMxc1", "RootMyc1", "RootMxb1", "RootMyb1", "OoPDefl1", "IPDefl1", "TipDxc1",
            "TipDyc1", "TTDspFA", "TTDspSS", "YawBrMxp", "YawBrMyp", "TwrBsMxt", "TwrBsMyt"]

run_dir, out = sys.argv[1], sys.argv[2]
rows = []
for path in glob.glob(os.path.join(run_dir, "w*.out")):
    wind = float(re.match(r"w([0-9.]+)\.out", os.path.basename(path)).group(1))
    f = FASTOutputFile(path)
    df = f.toDataFrame()
    df.columns = [c.split("_[")[0] for c in df.columns]
    df = df.loc[:, ~df.columns.duplicated()]
    t = df["Time"]
    if len(sys.argv) > 3 and t.iloc[-1] < float(sys.argv[3]) - 1e-6:
        continue  # still running
    last = df[t >= t.iloc[-1] - AVERAGE_S]
    # Whole revolutions only (blade 1 passing azimuth 0), so that the 1P gravity cycle of the
    # blade and tower loads averages out.
    wraps = [i for i in range(1, len(last)) if last["Azimuth"].iloc[i] < last["Azimuth"].iloc[i - 1] - 180.0]
    last = last.iloc[wraps[0]:wraps[-1]]
    rows.append((wind, [last[c].mean() for c in CHANNELS], t.iloc[-1]))
rows.sort()
units = {c.split("_[")[0]: c.split("_[")[1].rstrip("]") for c in FASTOutputFile(path).toDataFrame().columns if "_[" in c}
with open(out, "w") as fh:
    fh.write("# OpenFAST v5.0.0 (commit 2895884d2, gfortran 12.2, double precision): NREL 5-MW land turbine, flexible\n")
    fh.write("# (ElastoDyn: blade flap/edge, tower, drivetrain, generator DOFs; AeroDyn15 with the r-test switches, UA_Mod 3;\n")
    fh.write("# ServoDyn with the baseline DISCON compiled from the r-test source), steady uniform wind without shear.\n")
    fh.write(f"# Each row: means over the whole revolutions within the last {AVERAGE_S:g} s of a {rows[0][2]:g} s run started from gale's steady rotor speed and pitch.\n")
    fh.write("# Inputs and commands: tests/data/openfast/README.md (section 'Flexible steady states').\n")
    fh.write("# units: wind_speed (m/s), " + ", ".join(f"{c} ({units.get(c, '-')})" for c in CHANNELS) + "\n")
    fh.write("wind_speed," + ",".join(CHANNELS) + "\n")
    for wind, vals, _ in rows:
        fh.write(f"{wind:g}," + ",".join(f"{v:.7g}" for v in vals) + "\n")
print(f"{len(rows)} wind speeds -> {out}")
