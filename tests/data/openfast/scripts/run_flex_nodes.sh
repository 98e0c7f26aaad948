#!/bin/bash
# run_flex_nodes.sh NAME PRECONE BLADEDOF WIND RPM [TMAX]: a fixed-speed steady case of the edited
# v5 deck with blade 1's AeroDyn node outputs (OpenFAST v5.0.0). Run in the deck's folder with
# mk.sh beside it. PRECONE in ElastoDyn's sign (-2.5 the deck's), BLADEDOF True or False (flap
# 1, flap 2 and edge DOFs), generator, drivetrain, yaw and tower DOFs off; OPENFAST: the binary.
# The kept table openfast_5mw_flex_nodes_10mps.csv: NAME tf25 -2.5 True 10 11.204956 90 and
# NAME tr25 -2.5 False 10 11.204956 90, five revolutions averaged (README there).
n=$1; pc=$2; bd=$3; w=$4; rpm=$5; t=${6:-60}
sed -e "s/^ *[-0-9.]* *PreCone(\([123]\))/   $pc   PreCone(\1)/" \
    -e "s/^True *\(FlapDOF1\|FlapDOF2\|EdgeDOF\)/$bd   \1/" \
    -e "s/^True *\(GenDOF\|DrTrDOF\|YawDOF\|TwFADOF1\|TwFADOF2\|TwSSDOF1\|TwSSDOF2\)/False   \1/" \
    -e "s/^ *[0-9.]* *RotSpeed /   $rpm   RotSpeed /" \
    -e 's/^"OoPDefl1"/"OoPDefl1"\n"TipDzc1"\n"RootMyc1"\n"RootMxc1"\n"TipDxc1"/' \
    NRELOffshrBsline5MW_Onshore_ElastoDyn.dat > ${n}_ED.dat
sed -e 's/^ *0 *BldNd_BladesOut/          1   BldNd_BladesOut/' \
    -e 's/^"Vx, Vy, VUndx, Alpha, Phi, AxInd, TnInd, Cl, Cd, Fn, Ft, Vrel"/"Vx, Vy, VUndx, VDisx, STVx, STVy, Alpha, Theta, Phi, Curve, Toe, AxInd, TnInd, Cl, Cd, Fn, Ft, Fx, Fy, Vrel, BEM_F_qs, Vindx, Vindy"/' \
    -e 's/^"RtSpeed, RtTSR, RtVAvgxh, RtAeroPwr, RtAeroCp, RtAeroCt, RtAeroFxh, RtAeroMxh, RtArea"/"RtSpeed, RtTSR, RtVAvgxh, RtAeroPwr, RtAeroCp, RtAeroCt, RtAeroFxh, RtAeroMxh, RtArea"/' \
    NRELOffshrBsline5MW_Onshore_AeroDyn.dat > ${n}_AD.dat
./mk.sh $w $t
mv w${w}.fst ${n}.fst
sed -i -e "s#\"NRELOffshrBsline5MW_Onshore_ElastoDyn.dat\"#\"${n}_ED.dat\"#" -e "s#\"NRELOffshrBsline5MW_Onshore_AeroDyn.dat\"#\"${n}_AD.dat\"#" ${n}.fst
${OPENFAST:-/tmp/of/build/glue-codes/openfast/openfast} ${n}.fst > ${n}.log 2>&1
echo "$n rc=$?"
