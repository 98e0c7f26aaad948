#!/bin/bash
# Six seeds of the ten-minute turbulent cases at 12 and 18 m/s (OpenFAST v5.0.0, baseline DISCON,
# TurbSim of the same build). Seed 1 is run_turb.sh's (deck_v5/ts_<W>mps.inp, RandSeed1 1012 and
# 1018); seeds 2..6 take RandSeed1 = 1012 + 1000 s + W, all else of the same input. Run in the
# folder of the edited v5 deck after run_turb.sh (which wrote t<W>_ED.dat, t<W>_IW.dat, t<W>.fst).
# OPENFAST, TURBSIM: the binaries; TURB: where the fields go; HERE: this folder.
# With UA=0 (or UA0=1) it runs the same cases with AeroDyn's UA_Mod 0 (quasi-steady static
# polars) on the fields already made, all six seeds, into ../openfast_5mw_turbulent_seeds_ua0.csv;
# with UA=4 with UA_Mod 4 (Beddoes-Leishman, HGM's four states) into ..._seeds_ua4.csv.
OPENFAST=${OPENFAST:-openfast}
TURBSIM=${TURBSIM:-turbsim}
TURB=${TURB:-.}
HERE=$(cd "$(dirname "$0")" && pwd)
[ "${UA0:-0}" = 1 ] && UA=0
if [ -n "${UA:-}" ]; then
  m=$UA
  sed -e "s/^ *3 *UA_Mod /$m                      UA_Mod /" NRELOffshrBsline5MW_Onshore_AeroDyn.dat > ua${m}_AD.dat
  p=u; [ "$m" != 0 ] && p=u$m
  for w in 12 18; do
    for s in 1 2 3 4 5 6; do
      f=k${w}_s$s.fst; [ $s = 1 ] && f=t$w.fst
      sed -e "s#\"NRELOffshrBsline5MW_Onshore_AeroDyn.dat\"#\"ua${m}_AD.dat\"#" $f > ${p}_${w}_s$s.fst
      "$OPENFAST" ${p}_${w}_s$s.fst > ${p}_${w}_s$s.log 2>&1
      echo "UA_Mod $m, $w m/s seed $s rc=$?"
    done
  done
  {
    head -1 "$HERE/../openfast_5mw_turbulent_seeds_ua$m.csv" 2>/dev/null || echo "# (header: see README)"
    echo "wind_speed,seed,channel,m,mean,std,del"
    for w in 12 18; do
      for s in 1 2 3 4 5 6; do python3 "$HERE/compare_turbulent.py" --rows $w $s ${p}_${w}_s$s.out; done
    done
  } > openfast_5mw_turbulent_seeds_ua$m.csv
  exit 0
fi
for s in 2 3 4 5 6; do
  for w in 12 18; do
    seed=$((1012 + 1000 * s + w))
    sed -e "s/^ *[0-9]* *RandSeed1/      $seed   RandSeed1/" "$HERE/../deck_v5/ts_${w}mps.inp" > "$TURB/ts${w}_s$s.inp"
    "$TURBSIM" "$TURB/ts${w}_s$s.inp" > "$TURB/ts${w}_s$s.log" 2>&1 || { echo "TurbSim failed: $w m/s seed $s"; exit 1; }
    sed -e "s#^\"[^\"]*\" *FileName_BTS#\"$TURB/ts${w}_s$s.bts\"    FileName_BTS#" t${w}_IW.dat > k${w}_s${s}_IW.dat
    sed -e "s#\"t${w}_IW.dat\"#\"k${w}_s${s}_IW.dat\"#" t${w}.fst > k${w}_s$s.fst
    "$OPENFAST" k${w}_s$s.fst > k${w}_s$s.log 2>&1
    echo "$w m/s seed $s rc=$?"
  done
done
# OpenFAST's statistics per seed, as ../openfast_5mw_turbulent_seeds.csv holds them.
{
  head -1 "$HERE/../openfast_5mw_turbulent_seeds.csv"
  echo "wind_speed,seed,channel,m,mean,std,del"
  for w in 12 18; do
    python3 "$HERE/compare_turbulent.py" --rows $w 1 t$w.out
    for s in 2 3 4 5 6; do python3 "$HERE/compare_turbulent.py" --rows $w $s k${w}_s$s.out; done
  done
} > openfast_5mw_turbulent_seeds.csv
