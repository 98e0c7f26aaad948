#!/bin/bash
# AeroDyn's UnsteadyAero driver (OpenFAST v5.0.0, 2895884d2, `make unsteadyaero_driver`) with
# UAMod 4 (Beddoes-Leishman, HGM's four continuous states) on the NREL 5-MW's DU25_A17 airfoil
# (../shared/nrel5mw/5MW_Baseline/Airfoils from the project root), chord 3 m, relative speed
# 40 m/s, the angle of attack prescribed (SimMod 2, omega 0: it changes as an inflow would
# change it, not by pitching) as mean + amplitude sin(2 pi 1 Hz t), dt 1 ms over 3 s:
# "att" 4 +- 2 deg, "stall" 10 +- 6 deg. Writes ../aerodyn_ua_hgm_du25.csv, every 10 ms.
# UADRIVER: the driver binary; AIRFOILS: the folder with DU25_A17.dat and its coordinates.
# Needs python3 with openfast_io (reads the driver's binary output).
set -e
UADRIVER=${UADRIVER:-unsteadyaero_driver}
HERE=$(cd "$(dirname "$0")" && pwd)
AIRFOILS=${AIRFOILS:-$HERE/../../../../../shared/nrel5mw/5MW_Baseline/Airfoils}
W=$(mktemp -d)
cp "$AIRFOILS/DU25_A17.dat" "$AIRFOILS/DU25_A17_coords.txt" "$W/"
cd "$W"
python3 - <<'PY'
import math
for name, mean, amp in [("att", 4.0, 2.0), ("stall", 10.0, 6.0)]:
    dt, T, f = 0.001, 3.0, 1.0
    with open(f"pa_{name}.csv", "w") as o:
        o.write("Time_[s], Alpha_[deg], VRel_[m/s], omega_[rad/s]\n")
        for i in range(int(round(T / dt)) + 2):
            t = i * dt
            o.write(f"{t:.4f}, {mean + amp * math.sin(2 * math.pi * f * t):.8f}, 40.0, 0.0\n")
    sections = [
        ("Environmental Conditions", ["1.225 FldDens", "1.464E-05 KinVisc", "335.0 SpdSound"]),
        ("UnsteadyAero", ["4 UAMod", "True Flookup"]),
        ("Airfoil Properties", ['"DU25_A17.dat" AirFoil', "3.0 Chord", "0 -0.25 Vec_AQ", "0 0.5 Vec_AT", "True UseCm"]),
        ("Simulation Control", ["2 SimMod"]),
        ("Reduced frequency model", ["40 InflowVel", "3 NCycles", "1000 StepsPerCycle", "1.0 Frequency", "2.0 Amplitude", "4.0 Mean", "0 Phase"]),
        ("Prescribed Aero model", [f"{T} TMax_PA", f"{dt} DT_PA", f'"pa_{name}.csv" AeroTSFile']),
        ("Elastic section model", ["3 TMax", "0.001 DT", "F F F activeDOFs", "0 0 0 initPos", "0 0 0 initVel",
            "1 0 0 GFScaling1", "0 1 0 GFScaling2", "0 0 1 GFScaling3", "1 0 0 MassMatrix1", "0 1 0 MassMatrix2",
            "0 0 1 MassMatrix3", "0 0 0 DampMatrix1", "0 0 0 DampMatrix2", "0 0 0 DampMatrix3", "0 0 0 StifMatrix1",
            "0 0 0 StifMatrix2", "0 0 0 StifMatrix3", "0 Twist", "1 InflowMod", "40 0 Inflow", '"unused" InflowTSFile',
            "1 MotionMod", '"unused" MotionTSFile']),
        ("Outputs", ["False SumPrint", "False WrAFITables"]),
    ]
    lines = ["----- UnsteadyAero Driver Input File -----", f"gale tests: DU25_A17, HGM, {name}", "False Echo"]
    for title, keys in sections:
        lines.append(f"----- {title} -----")
        lines += keys
    open(f"ua_{name}.dvr", "w").write("\n".join(lines) + "\n")
PY
for n in att stall; do "$UADRIVER" ua_$n.dvr > ua_$n.log 2>&1 || { cat ua_$n.log; exit 1; }; done
python3 - "$HERE/../aerodyn_ua_hgm_du25.csv" <<'PY'
import sys
from openfast_io.FAST_output_reader import FASTOutputFile
out = open(sys.argv[1], "w")
out.write("# AeroDyn UnsteadyAero driver, OpenFAST v5.0.0 (2895884d2), UAMod 4 (HGM), FLookup True, DU25_A17 "
          "(NREL 5-MW deck), chord 3 m, Vrel 40 m/s, prescribed alpha = mean + amp sin(2 pi t), omega 0, dt 1 ms; "
          "every 10th step (scripts/make_ua_hgm.sh). case 1: 4 +- 2 deg (att), 2: 10 +- 6 deg (stall); cl_qs, cd_qs: the static polar at alpha.\n")
out.write("case,time_s,alpha_deg,alpha_e_deg,cl,cd,x4,cl_qs,cd_qs\n")
for k, n in [(1, "att"), (2, "stall")]:
    df = FASTOutputFile(f"ua_{n}.outb").toDataFrame()
    for i in range(0, len(df), 10):
        r = df.iloc[i]
        out.write(f"{k},{r['Time_[s]']:.4f},{r['Alpha_[deg]']:.6f},{r['alphaE_[deg]']:.6f},{r['Cl_[-]']:.6f},"
                  f"{r['Cd_[-]']:.6f},{r['x4_[-]']:.6f},{r['Cl_qs_Q_[-]']:.6f},{r['Cd_qs_Q_[-]']:.6f}\n")
PY
rm -rf "$W"
