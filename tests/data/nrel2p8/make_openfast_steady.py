"""Steady operating points of the NREL 2.8-127 in OpenFAST with its ROSCO, for
tests/controller_library.rs: writes openfast_2p8_rosco_steady.csv here.

OpenFAST v5.0.0 (2895884d2, `make openfast`) on the model of ../shared/nrel2p8 as shipped
(ElastoDyn with its flexible blades, tower DOFs off; AeroDyn15 with the prebend, UA_Mod 3,
Skew_Mod 1; ServoDyn with ROSCO 2.10.6's libdiscon.so from the `rosco` wheel and the model's
DISCON.IN), steady uniform wind without shear (InflowWind WindType 1, HWindSpeed set per case),
240 s, means over 200-240 s. Initial rotor speed and pitch per case from gale's own steady curve
(STEADY_CSV, `gale steady --turbine T --wind 7:12:0.5 --settle 150`, T the built-in with
`[controller] kind = "dll"`), only to shorten the settling.

Usage: python3 make_openfast_steady.py OPENFAST LIBDISCON STEADY_CSV WORKDIR [MODEL_DIR]
"""
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pandas as pd
from openfast_io.FAST_output_reader import FASTOutputFile

openfast, lib, steady_csv, work = sys.argv[1:5]
here = os.path.dirname(os.path.abspath(__file__))
src = sys.argv[5] if len(sys.argv) > 5 else os.path.join(here, "../../../../shared/nrel2p8")
os.makedirs(work, exist_ok=True)


def sub(text, key, val):
    pat = re.compile(r"^(\s*)(\S+)(\s+" + re.escape(key) + r"(?=\s))", re.M)
    assert pat.search(text), key
    return pat.sub(lambda m: m.group(1) + str(val) + m.group(3), text, count=1)


if not os.path.isdir(os.path.join(work, "Airfoils")):
    shutil.copytree(os.path.join(src, "Airfoils"), os.path.join(work, "Airfoils"))
for f in os.listdir(src):
    if f.endswith((".dat", ".IN", ".txt")):
        shutil.copy(os.path.join(src, f), os.path.join(work, f))
ad = open(os.path.join(work, "NREL-2p8-127_AeroDyn15.dat")).read()
ad = ad.replace('"B1Azimuth"\n', '"B1Azimuth"\n"RtAeroCp"\n"RtAeroCt"\n"RtTSR"\n', 1)
open(os.path.join(work, "NREL-2p8-127_AeroDyn15.dat"), "w").write(sub(ad, "BldNd_BladesOut", 0))
sd = open(os.path.join(work, "NREL-2p8-127_ServoDyn.dat")).read().replace('"DISCON_LIB_PATH"', f'"{lib}"')
open(os.path.join(work, "NREL-2p8-127_ServoDyn.dat"), "w").write(sd)
st = pd.read_csv(steady_csv, skiprows=[1])
tags = []
for _, r in st.iterrows():
    w = float(r.wind_speed)
    tag = f"w{w:04.1f}"
    open(os.path.join(work, tag + "_Inflow.dat"), "w").write(
        sub(open(os.path.join(src, "NREL-2p8-127_InflowFile.dat")).read(), "HWindSpeed", w))
    ed = sub(open(os.path.join(src, "NREL-2p8-127_ElastoDyn.dat")).read(), "RotSpeed", float(r.RotSpeed))
    for k in ("BlPitch(1)", "BlPitch(2)", "BlPitch(3)"):
        ed = sub(ed, k, float(r.BldPitch1))
    open(os.path.join(work, tag + "_ED.dat"), "w").write(ed)
    fst = open(os.path.join(src, "NREL-2p8-127.fst")).read()
    fst = sub(sub(sub(fst, "TMax", 240.0), "DT_Out", 0.05), "OutFileFmt", 2)
    fst = fst.replace('"NREL-2p8-127_InflowFile.dat"', f'"{tag}_Inflow.dat"').replace(
        '"NREL-2p8-127_ElastoDyn.dat"', f'"{tag}_ED.dat"')
    open(os.path.join(work, tag + ".fst"), "w").write(fst)
    tags.append((w, tag))


def run(tag):
    with open(os.path.join(work, tag + ".log"), "w") as log:
        subprocess.run([openfast, tag + ".fst"], cwd=work, stdout=log, stderr=subprocess.STDOUT, check=True)


with ThreadPoolExecutor(2) as pool:
    list(pool.map(run, [t for _, t in tags]))
cols = ["RotSpeed_[rpm]", "BldPitch1_[deg]", "GenPwr_[kW]", "GenTq_[kN-m]", "RtAeroCp_[-]", "RtAeroCt_[-]", "RtTSR_[-]"]
with open(os.path.join(here, "openfast_2p8_rosco_steady.csv"), "w") as o:
    o.write("# OpenFAST v5.0.0 (2895884d2) with ROSCO 2.10.6 (libdiscon.so of the rosco wheel) on the NREL 2.8-127 model "
            "of ../shared/nrel2p8 as shipped (prebend, UA_Mod 3, Skew_Mod 1, flexible blades, tower DOFs off), steady "
            "uniform wind, means over 200-240 s of 240 s (make_openfast_steady.py).\n")
    o.write("wind_speed,RotSpeed,BldPitch1,GenPwr,GenTq,RtAeroCp,RtAeroCt,RtTSR\n")
    for w, tag in tags:
        d = FASTOutputFile(os.path.join(work, tag + ".outb")).toDataFrame()
        m = d[d["Time_[s]"] >= 200.0][cols].mean()
        o.write(f"{w}," + ",".join(f"{m[c]:.6g}" for c in cols) + "\n")
