#!/bin/bash
# 660 s turbulent cases (TurbSim class B fields, 15x15) of the NREL 5-MW, OpenFAST v5.0.0, baseline DISCON.
# Run in the folder of the edited v5 deck. OPENFAST: the openfast binary; STEADY: the output of
# `gale steady --wind 4:25:1` (initial rotor speed and pitch); TURB: the folder of the TurbSim fields.
OPENFAST=${OPENFAST:-openfast}
STEADY=${STEADY:-gale_steady.csv}
TURB=${TURB:-.}
for w in 12 18; do
  read rpm pitch < <(awk -F, -v w=$w 'NR>2 && $1==w {print $2, $6}' "$STEADY")
  sed -e "s/^ *[0-9.]* *RotSpeed /   $rpm   RotSpeed /" -e "s/^ *[0-9.]* *BlPitch(\([123]\))/   $pitch   BlPitch(\1)/" NRELOffshrBsline5MW_Onshore_ElastoDyn.dat > t${w}_ED.dat
  sed -e "s#^\"[^\"]*\" *FileName_BTS#\"$TURB/ts_${w}mps.bts\"    FileName_BTS#" ../5MW_Baseline/NRELOffshrBsline5MW_InflowWind_12mps.dat > t${w}_IW.dat
  sed -e "s/^ *60 *TMax/        660   TMax/" -e 's/^True *Echo/False         Echo/' \
      -e "s#\"../5MW_Baseline/NRELOffshrBsline5MW_InflowWind_12mps.dat\"#\"t${w}_IW.dat\"#" \
      -e "s#\"NRELOffshrBsline5MW_Onshore_ElastoDyn.dat\"#\"t${w}_ED.dat\"#" \
      -e 's/^"default" *DT_Out/       0.05   DT_Out/' \
      -e 's/^ *2 *OutFileFmt/          1   OutFileFmt/' 5MW_Land_DLL_WTurb.fst > t${w}.fst
  "$OPENFAST" t${w}.fst > t${w}.log 2>&1
  echo "turb $w rc=$? $(date +%T)"
done
echo TURBDONE
