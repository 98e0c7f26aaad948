#!/bin/bash
# Cp and Ct of the NREL 2.8-127's rigid rotor from AeroDyn's driver (OpenFAST v5.0.0, 2895884d2,
# `make aerodyn_driver`), static polars (UA_Mod 0), no skew model (Skew_Mod 0), no tower, the
# model's AeroDyn15 file and airfoils otherwise (../shared/nrel2p8 from the project root):
# uniform 8 m/s, combined cases at (TSR, pitch) = (10.62, 8.276), (8, 0), (9, 4), (11, 10),
# (6, 0), HubRad 2, PreCone -3 deg, averaged over 20-30 s. Three runs: the blade straight
# (BlCrvAC and BlCrvAng zeroed, as gale imports it) with the shaft tilt 0 and with the model's
# 5 deg, and the blade as it is (prebend) with 5 deg and with the tilt 0. Writes aerodyn_2p8_cp.csv here.
# ADDRIVER: the driver binary; SHARED: the folder with the model.
set -e
ADDRIVER=${ADDRIVER:-aerodyn_driver}
HERE=$(cd "$(dirname "$0")" && pwd)
SHARED=${SHARED:-$HERE/../../../../shared/nrel2p8}
W=$(mktemp -d)
cp -r "$SHARED/Airfoils" "$W/"
cp "$SHARED/NREL-2p8-127_AeroDyn15_blade.dat" "$W/blade_bent.dat"
cd "$W"
python3 - "$SHARED" "$HERE/../openfast/ad_5mw.dvr" <<'PY'
import math, sys
S, template = sys.argv[1], sys.argv[2]
ad = open(S + "/NREL-2p8-127_AeroDyn15.dat").read().split("\n")
ad = [("0                      UA_Mod " + l.split("UA_Mod", 1)[1]) if " UA_Mod " in l else l for l in ad]
ad = [("0                      Skew_Mod " + l.split("Skew_Mod", 1)[1]) if " Skew_Mod " in l else l for l in ad]
ad = "\n".join(ad)
ad = ad.replace('"B3Azimuth"\nEND', '"B3Azimuth"\n"RtAeroCp"\n"RtAeroCt"\n"RtArea"\nEND', 1)
ad = ad[: ad.index("====== Outputs for all blade stations")]
blade = []
for l in open("blade_bent.dat").read().split("\n"):
    p = l.split()
    if len(p) >= 7 and len(p[0]) > 5 and all(c in "0123456789.eE+-" for c in p[0]):
        p[1] = "0.0"; p[3] = "0.0"
        l = "  ".join(p)
    blade.append(l)
open("blade_straight.dat", "w").write("\n".join(blade))
R, U = 63.45678601946693, 8.0
cases = [(10.62, 8.276), (8.0, 0.0), (9.0, 4.0), (11.0, 10.0), (6.0, 0.0)]
rows = "\n".join(f"    {U}   0.0   {l * U / R * 60 / (2 * math.pi):.5f}   {p:.4f}   0.   0.01  30    0    0   0" for l, p in cases)
dvr = open(template).read()
a, b = dvr.index("         6  NumCases"), dvr.index("----- Output Settings")
dvr = dvr[:a] + f"         {len(cases)}  NumCases\nHWndSpeed  PLExp  RotSpd  Pitch   Yaw   dT    Tmax  DOF  Amplitude Frequency\n(m/s)      (-)    (rpm)   (deg)  (deg)  (s)   (s)   (-)   (-)       (Hz)\n{rows}\n" + dvr[b:]
for name, bl, tilt in [("straight_t0", "straight", 0.0), ("straight_t5", "straight", -4.999629720311564), ("bent_t5", "bent", -4.999629720311564), ("bent_t0", "bent", 0.0)]:
    geo = {"HubRad(1)": "2.0", "HubHt(1)": "88.0535", "Overhang(1)": "-5.0", "ShftTilt(1)": str(tilt), "Precone(1)": "-3.0", "Twr2Shft(1)": "1.1177004388298077"}
    out = []
    for l in dvr.split("\n"):
        p = l.split()
        if len(p) == 2 and p[1] in geo:
            l = f"   {geo[p[1]]}    {p[1]}"
        out.append(l)
    open(f"AD_{name}.dat", "w").write(ad.replace('"NREL-2p8-127_AeroDyn15_blade.dat"', f'"blade_{bl}.dat"') + "END\n")
    open(f"{name}.dvr", "w").write("\n".join(out).replace('"AeroDyn.dat"', f'"AD_{name}.dat"'))
PY
for n in straight_t0 straight_t5 bent_t5 bent_t0; do "$ADDRIVER" $n.dvr > $n.log 2>&1 || { cat $n.log; exit 1; }; done
python3 - "$HERE/aerodyn_2p8_cp.csv" <<'PY'
import sys
cases = [(10.62, 8.276), (8.0, 0.0), (9.0, 4.0), (11.0, 10.0), (6.0, 0.0)]
def mean(f):
    L = open(f).read().split("\n")
    i = [k for k, l in enumerate(L) if l.split()[:1] == ["Time"]][0]
    h = L[i].split()
    d = [list(map(float, l.split())) for l in L[i + 2:] if l.strip()]
    d = [r for r in d if r[0] >= 20.0]
    return {k: sum(r[j] for r in d) / len(d) for j, k in enumerate(h)}
with open(sys.argv[1], "w") as o:
    o.write("# AeroDyn driver, OpenFAST v5.0.0 (2895884d2), NREL 2.8-127 rigid rotor, UA_Mod 0, Skew_Mod 0, no tower, 8 m/s "
            "uniform, PreCone -3 deg; blade 0 = straight (BlCrvAC, BlCrvAng zeroed), 1 = the model's prebend; tilt_deg the "
            "shaft's upward tilt; Cp, Ct averaged over 20-30 s, referred to AeroDyn's RtArea (pi times the square of the largest node distance from the shaft axis, rt_area_m2) (make_aerodyn_cp.sh).\n")
    o.write("tsr,pitch_deg,blade,tilt_deg,cp,ct,rt_area_m2\n")
    for name, blade, tilt in [("straight_t0", 0, 0.0), ("straight_t5", 0, 5.0), ("bent_t5", 1, 5.0), ("bent_t0", 1, 0.0)]:
        for k, (l, p) in enumerate(cases, 1):
            m = mean(f"{name}.{k}.out")
            o.write(f"{l},{p},{blade},{tilt},{m['RtAeroCp']:.6f},{m['RtAeroCt']:.6f},{m['RtArea']:.3f}\n")
PY
rm -rf "$W"
