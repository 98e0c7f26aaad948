#!/bin/bash
# gale on the TurbSim fields of the ten-minute comparison (deck_v5/ts_12mps.inp, ts_18mps.inp):
# the built-in NREL 5-MW, 60 s transient and 600 s analysed, dt 0.0125 s, output every 4th step
# (0.05 s), once without dynamic wake (as the OpenFAST deck, DBEMT_Mod 0) and once with gale's
# defaults. GALE: the gale binary; TURB: the folder of the .bts files. Writes t<W>_dw<false|true>/
# and prints the comparison with OpenFAST's kept statistics.
GALE=${GALE:-gale}
TURB=${TURB:-.}
HERE=$(cd "$(dirname "$0")" && pwd)
for w in 12 18; do
  for dw in false true; do
    n=t${w}_dw$dw
    cat > $n.toml <<SPEC
name = "$n"
turbine = "nrel5mw"
wind_speeds = [$w.0]
seeds = 1
duration_s = 600.0
transient_s = 60.0
dt_s = 0.0125
controller_dt_s = 0.0125
decimation = 4
timeseries = ["ws$w.00_s0"]
timeseries_format = ["out"]
[turbulence]
bts = "$TURB/ts_${w}mps.bts"
[aero]
dynamic_wake = $dw
SPEC
    # A fresh run: gale run resumes an existing output folder, which would keep old results.
    rm -rf "$n"
    "$GALE" run $n.toml --backend cpu --out $n > $n.log 2>&1 || { echo "$n failed, see $n.log"; exit 1; }
    echo "== $n"
    python3 "$HERE/compare_turbulent.py" --stats "$HERE/../openfast_5mw_turbulent_stats.csv" $w $n/timeseries/ws$w.00_s0.out
  done
done
