#!/bin/bash
# Tower free decay of the parked turbine (run after make_parked.sh, in the folder of the edited v5
# deck): ElastoDyn alone as parked.fst, 150 s, from a 0.3 m side-side and then a 0.3 m fore-aft
# tower-top displacement (ElastoDyn's TTDspSS / TTDspFA initial conditions), one run each.
sed -e 's/^ *150 *TMax/        150   TMax/' -e 's#"p_ED.dat"#"pss_ED.dat"#' parked.fst > pss.fst
for d in SS FA; do
  sed -e "s/^ *[-0-9.]* *TTDsp$d /   0.3   TTDsp$d /" p_ED.dat > pss_ED.dat
  "${OPENFAST:-openfast}" pss.fst > pss.log 2>&1 && cp pss.out decay_$d.out
done
# The table: Time, TTDspSS of decay_SS.out, TTDspFA of decay_FA.out, every 8th step.
python3 - <<'PY'
from openfast_io.FAST_output_reader import FASTOutputFile
def load(p):
    df = FASTOutputFile(p).toDataFrame()
    df.columns = [c.split('_[')[0] for c in df.columns]
    return df.loc[:, ~df.columns.duplicated()]
ss, fa = load('decay_SS.out'), load('decay_FA.out')
with open('openfast_5mw_tower_decay.csv', 'w') as f:
    f.write('# OpenFAST v5.0.0, ElastoDyn alone, parked (scripts/make_decay.sh): free decay from TTDspSS = 0.3 m (column TTDspSS) and from TTDspFA = 0.3 m (column TTDspFA), separate runs; every 8th step (0.05 s). Units: s, m, m.\n')
    f.write('Time,TTDspSS,TTDspFA\n')
    for i in range(0, len(ss), 8):
        f.write('%.4f,%.6e,%.6e\n' % (ss['Time'].iloc[i], ss['TTDspSS'].iloc[i], fa['TTDspFA'].iloc[i]))
PY
