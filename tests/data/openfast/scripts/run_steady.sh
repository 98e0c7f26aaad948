#!/bin/bash
# Flexible steady states of the NREL 5-MW (OpenFAST v5.0.0, baseline DISCON): one 120 s run per wind
# speed in steady uniform wind (no shear), initial rotor speed and pitch from gale's steady curve.
# Run in the folder of the edited v5 deck. OPENFAST: the openfast binary; STEADY: the output of
# `gale steady --wind 4:25:1` (initial rotor speed and pitch); TURB: the folder of the TurbSim fields.
OPENFAST=${OPENFAST:-openfast}
STEADY=${STEADY:-gale_steady.csv}
TURB=${TURB:-.}
tail -n +3 "$STEADY" | while IFS=, read w rpm gs pw tq pitch rest; do
  sed -e "s/^ *[0-9.]* *RotSpeed /   $rpm   RotSpeed /" -e "s/^ *[0-9.]* *BlPitch(\([123]\))/   $pitch   BlPitch(\1)/" NRELOffshrBsline5MW_Onshore_ElastoDyn.dat > w${w}_ED.dat
  ./mk.sh $w 120
  sed -i "s#\"NRELOffshrBsline5MW_Onshore_ElastoDyn.dat\"#\"w${w}_ED.dat\"#" w${w}.fst
  "$OPENFAST" w${w}.fst > w${w}.log 2>&1
  echo "$w rc=$? $(date +%T)"
done
echo ALLDONE
