"""Cp and Ct of the NREL 2.8-127's rigid rotor from CCBlade, set up as the ROSCO toolbox sets it
up when it writes a rotor-performance table (rosco 2.10.6, `rosco.toolbox.turbine`,
`load_blade_info` and `load_from_ccblade`): the AeroDyn blade's BlSpn + HubRad, BlChord,
BlTwist and BlAFID (prebend not passed), each airfoil's single table, ElastoDyn's TipRad,
HubRad, PreCone and ShftTilt (signs flipped as CCBlade wants them), hub height TowerHt +
Twr2Shft, the .fst's AirDens and KinVisc, 8 azimuthal sectors, no yaw, CCBlade's defaults
otherwise (tip and hub loss, wake rotation, drag in the induction), at 10.68 m/s (the table's
wind speed). Two shears: the toolbox's power law 0.2, and uniform wind.

The points are the TSR and pitch grid of ../shared/nrel2p8/NREL-2p8-127_Cp_Ct_Cq.txt with
TSR 4-11 and pitch -2..15 deg. Writes ccblade_2p8_cp.csv next to this script.

Needs openfast_io 5.0.0 and CCBlade from the wisdem 4.2.9 wheel (PyPI). wisdem's own
__init__ imports openmdao; this script loads only its ccblade subpackage, so
`pip install --no-deps wisdem==4.2.9` is enough.
Usage: python3 make_ccblade_cp.py [MODEL_DIR]   (default ../../../../shared/nrel2p8)
"""
import importlib.util
import os
import sys
import types

import numpy as np
from openfast_io.FAST_reader import InputReader_OpenFAST

here = os.path.dirname(os.path.abspath(__file__))
model = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "../../../../shared/nrel2p8")
pkg = os.path.dirname(importlib.util.find_spec("wisdem").origin)
stub = types.ModuleType("wisdem")
stub.__path__ = [pkg]
sys.modules["wisdem"] = stub
from wisdem.ccblade.ccblade import CCAirfoil, CCBlade  # noqa: E402

reader = InputReader_OpenFAST()
reader.FAST_InputFile = "NREL-2p8-127.fst"
reader.FAST_directory = model
reader.execute()
vt = reader.fst_vt
ed, blade = vt["ElastoDyn"], vt["AeroDynBlade"]
r_hub, r_tip = ed["HubRad"], ed["TipRad"]
foils = []
for sec in vt["AeroDyn"]["af_data"]:
    t = sec[sec[0]["NumTabs"] // 2] if sec[0]["NumTabs"] > 1 else sec[0]
    foils.append(CCAirfoil(np.array(t["Alpha"]), np.array([t["Re"]]), np.array(t["Cl"]), np.array(t["Cd"]), np.array(t["Cm"])))
af = [foils[k - 1] for k in np.array(blade["BlAFID"]).astype(int)]
rho = vt["Fst"]["AirDens"]
precone = ed["PreCone(1)"] if "PreCone(1)" in ed else ed["PreCone1"]

txt = open(os.path.join(model, "NREL-2p8-127_Cp_Ct_Cq.txt")).read().splitlines()


def vec(title):
    i = next(k for k, line in enumerate(txt) if title in line)
    return [float(x) for x in txt[i + 1].split()]


pitches, tsrs = vec("Pitch angle vector"), vec("TSR vector")
U = 10.68
with open(os.path.join(here, "ccblade_2p8_cp.csv"), "w") as o:
    o.write("# CCBlade (wisdem 4.2.9) on the NREL 2.8-127 model of ../shared/nrel2p8 (ROSCO 2.10.6 release), set up as "
            "the ROSCO toolbox sets it up for its Cp/Ct/Cq tables; 10.68 m/s; shear = power-law exponent about the hub "
            "height; Cp and Ct referred to the hub-height wind (make_ccblade_cp.py).\n")
    o.write("tsr,pitch_deg,shear,cp,ct\n")
    for shear in (0.2, 0.0):
        rotor = CCBlade(np.array(blade["BlSpn"]) + r_hub, np.array(blade["BlChord"]), np.array(blade["BlTwist"]), af,
                        r_hub, r_tip, ed["NumBl"], rho=rho, mu=vt["Fst"]["KinVisc"] * rho, precone=-precone,
                        tilt=-ed["ShftTilt"], yaw=0.0, shearExp=shear, hubHt=ed["TowerHt"] + ed["Twr2Shft"], nSector=8)
        for tsr in tsrs:
            for p in pitches:
                if 4 <= tsr <= 11 and -2 <= p <= 15:
                    out, _ = rotor.evaluate([U], [tsr * U / r_tip * 30 / np.pi], [p], coefficients=True)
                    o.write(f"{tsr},{p},{shear},{out['CP'][0]:.6f},{out['CT'][0]:.6f}\n")
