#!/bin/bash
# mk.sh WIND TMAX : steady-wind case files w<WIND>.fst / w<WIND>_IW.dat
w=$1; t=$2
sed -e "s/^ *8 *HWindSpeed/        $w   HWindSpeed/" ../5MW_Baseline/NRELOffshrBsline5MW_InflowWind_Steady8mps.dat > w${w}_IW.dat
sed -e "s/^ *60 *TMax/        $t   TMax/" -e 's/^True *Echo/False         Echo/' \
    -e "s#\"../5MW_Baseline/NRELOffshrBsline5MW_InflowWind_12mps.dat\"#\"w${w}_IW.dat\"#" \
    -e 's/^ *2 *OutFileFmt/          1   OutFileFmt/' 5MW_Land_DLL_WTurb.fst > w${w}.fst
