"""gale against OpenFAST over one turbulent case: means, standard deviations and 1 Hz DELs.

Usage: python3 compare_turbulent.py OPENFAST.out GALE.out [T0 T1] [--psd CHANNEL ...]
       python3 compare_turbulent.py --stats STATS.csv WIND GALE.out
       python3 compare_turbulent.py --rows WIND SEED OPENFAST.out    (CSV rows of its statistics)
       python3 compare_turbulent.py --seeds STATS.csv WIND GALE_1.out GALE_2.out ...
With --seeds, STATS.csv holds OpenFAST's statistics per seed (column seed, 1..n, in the order
of the gale files); over the seeds it prints the mean of the means, the mean of the standard
deviations and the DEL of all seeds together, (sum DEL_i^m / n)^(1/m) (each seed an equally
likely ten minutes), and the smallest and largest of the per-seed differences of the DELs.
Both files are OpenFAST text outputs (gale writes them with timeseries_format = ["out"]). The
window is T0..T1 (default 60..660 s). With --stats, OpenFAST's side is the kept statistics
(../openfast_5mw_turbulent_stats.csv, rows of wind speed WIND) over 60..660 s. DELs: rainflow counts (the `rainflow` package, ASTM E1049
with half cycles for the residue), DEL = (sum n S^m / N_eq)^(1/m), N_eq = T1 - T0 (1 Hz);
m = 10 for the blade roots and pitch, 4 otherwise. Needs openfast_io, numpy, rainflow.
"""
import sys
import numpy as np
import rainflow
from openfast_io.FAST_output_reader import FASTOutputFile

CHANNELS = [("RootMyb1", 10), ("RootMxb1", 10), ("RootMyc1", 10), ("RootMxc1", 10),
            ("TwrBsMyt", 4), ("TwrBsMxt", 4), ("LSShftTq", 4), ("RotThrust", 4),
            ("YawBrMyp", 4), ("GenPwr", 4), ("BldPitch1", 10), ("RotSpeed", 4),
            ("TTDspFA", 4), ("TTDspSS", 4), ("OoPDefl1", 10)]


def load(path):
    df = FASTOutputFile(path).toDataFrame()
    df.columns = [c.split("_[")[0] for c in df.columns]
    return df.loc[:, ~df.columns.duplicated()]


def del_of(x, m, neq):
    return (sum(n * r ** m for r, _, n, _, _ in rainflow.extract_cycles(x)) / neq) ** (1.0 / m)


def stats_rows(path, wind):
    import csv
    with open(path) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {r["channel"]: r for r in rows if float(r["wind_speed"]) == float(wind)}


def print_table(title, rows):
    """rows: (channel, m, (mean, std, DEL) of OpenFAST, the same of gale)."""
    rel = lambda x, y: f"{100 * (y / x - 1):+.1f} %" if abs(x) > 1e-9 else "-"
    print(title)
    print("| channel | m | mean OpenFAST | mean gale | Δ | std OpenFAST | std gale | Δ | DEL OpenFAST | DEL gale | Δ |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, m, (ma, sa, da), (mb, sb, db) in rows:
        print(f"| {name} | {m} | {ma:.4g} | {mb:.4g} | {rel(ma, mb)} | {sa:.4g} | {sb:.4g} | {rel(sa, sb)} | {da:.4g} | {db:.4g} | {rel(da, db)} |")


def stats_of(x, m, seconds):
    return x.mean(), x.std(), del_of(x, m, seconds)


if sys.argv[1:2] == ["--rows"]:
    wind, seed, of = sys.argv[2], sys.argv[3], load(sys.argv[4])
    of = of[(of["Time"] > 60.0 - 1e-9) & (of["Time"] <= 660.0 + 1e-9)]
    for name, m in CHANNELS:
        if name in of:
            mean, std, d = stats_of(of[name].to_numpy(), m, 600.0)
            print(f"{wind},{seed},{name},{m},{mean:.7g},{std:.7g},{d:.7g}")
    sys.exit(0)

if sys.argv[1:2] == ["--seeds"]:
    import csv
    wind, files = sys.argv[3], sys.argv[4:]
    with open(sys.argv[2]) as f:
        ref = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))
               if float(r["wind_speed"]) == float(wind)]
    gale = [load(p) for p in files]
    gale = [g[(g["Time"] > 60.0 - 1e-9) & (g["Time"] <= 660.0 + 1e-9)] for g in gale]
    rows, spread = [], {}
    for name, m in CHANNELS:
        of_seeds = {int(r["seed"]): r for r in ref if r["channel"] == name}
        if len(of_seeds) < len(files) or name not in gale[0]:
            continue
        a = [tuple(float(of_seeds[i + 1][k]) for k in ("mean", "std", "del")) for i in range(len(files))]
        b = [stats_of(g[name].to_numpy(), m, 600.0) for g in gale]
        agg = lambda v: (np.mean([x[0] for x in v]), np.mean([x[1] for x in v]),
                         np.mean([x[2] ** m for x in v]) ** (1.0 / m))
        rows.append((name, m, agg(a), agg(b)))
        spread[name] = [100 * (y[2] / x[2] - 1) for x, y in zip(a, b)]
    print_table(f"{len(files)} seeds at {wind} m/s, window 60-660 s of each", rows)
    print("\nper-seed DEL differences (gale against OpenFAST), smallest and largest:")
    for name, d in spread.items():
        print(f"  {name}: {min(d):+.1f} % .. {max(d):+.1f} %")
    sys.exit(0)

if sys.argv[1:2] == ["--stats"]:
    ref, ga = stats_rows(sys.argv[2], sys.argv[3]), load(sys.argv[4])
    ga = ga[(ga["Time"] > 60.0 - 1e-9) & (ga["Time"] <= 660.0 + 1e-9)]
    rows = [(name, m, tuple(float(ref[name][k]) for k in ("mean", "std", "del")),
             stats_of(ga[name].to_numpy(), m, 600.0))
            for name, m in CHANNELS if name in ref and name in ga]
    print_table(f"window 60-660 s: OpenFAST statistics of {sys.argv[2]} at {sys.argv[3]} m/s, gale {len(ga)} samples", rows)
    sys.exit(0)

argv = sys.argv[1:sys.argv.index("--psd")] if "--psd" in sys.argv else sys.argv[1:]
args = [a for a in argv if not a.startswith("--")]
of, ga = load(args[0]), load(args[1])
t0, t1 = (float(args[2]), float(args[3])) if len(args) > 3 else (60.0, 660.0)
sel = lambda df: df[(df["Time"] > t0 - 1e-9) & (df["Time"] <= t1 + 1e-9)]
of, ga = sel(of), sel(ga)
rows = [(name, m, stats_of(of[name].to_numpy(), m, t1 - t0), stats_of(ga[name].to_numpy(), m, t1 - t0))
        for name, m in CHANNELS if name in of and name in ga]
print_table(f"window {t0:g}-{t1:g} s: OpenFAST {len(of)} samples, gale {len(ga)} samples", rows)
if "--psd" in sys.argv:
    from scipy.signal import welch
    for name in sys.argv[sys.argv.index("--psd") + 1:]:
        fs = 1.0 / np.median(np.diff(of["Time"]))
        fa, pa = welch(of[name].to_numpy() - of[name].mean(), fs=fs, nperseg=4096)
        fb, pb = welch(ga[name].to_numpy() - ga[name].mean(), fs=1.0 / np.median(np.diff(ga["Time"])), nperseg=4096)
        print(f"\nPSD band energy of {name} (OpenFAST, gale, ratio):")
        for lo, hi in [(0, 0.1), (0.1, 0.3), (0.3, 0.4), (0.4, 0.7), (0.7, 1.0), (1.0, 2.0), (2.0, 5.0)]:
            ea = pa[(fa >= lo) & (fa < hi)].sum() * (fa[1] - fa[0])
            eb = pb[(fb >= lo) & (fb < hi)].sum() * (fb[1] - fb[0])
            print(f"  {lo:4.1f}-{hi:4.1f} Hz: {ea:.4g} {eb:.4g} {eb / ea if ea else float('nan'):.3f}")
