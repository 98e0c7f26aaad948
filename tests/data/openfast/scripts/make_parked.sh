#!/bin/bash
# Parked-under-gravity case of the v5 deck (run in the folder of the edited deck, see ../README.md):
# ElastoDyn alone, generator DOF off, blade 1 at azimuth 90 deg, rotor still, 150 s.
sed -e 's/^ *[0-9.]* *RotSpeed /          0   RotSpeed /' -e 's/^ *[0-9.]* *Azimuth /         90   Azimuth /' \
    -e 's/^True *GenDOF/False         GenDOF/' NRELOffshrBsline5MW_Onshore_ElastoDyn.dat > p_ED.dat
sed -e 's/^ *60 *TMax/        150   TMax/' -e 's/^True *Echo/False         Echo/' -e 's/^ *1 *CompInflow/          0   CompInflow/' \
    -e 's/^ *2 *CompAero/          0   CompAero/' -e 's/^ *1 *CompServo/          0   CompServo/' \
    -e 's#"NRELOffshrBsline5MW_Onshore_ElastoDyn.dat"#"p_ED.dat"#' -e 's/^ *2 *OutFileFmt/          1   OutFileFmt/' \
    5MW_Land_DLL_WTurb.fst > parked.fst
"${OPENFAST:-openfast}" parked.fst
