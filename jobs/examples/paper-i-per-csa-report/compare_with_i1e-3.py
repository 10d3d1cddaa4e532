#!/usr/bin/env python3
"""The sweep at the per-CSA time scaling (this run) against the same sweep at I = 1e-3 for every CSA
(../paper-report/tests.csv), test by test: same seeds, so the same packings, and at 0.4 % the same test.

For each CSA, and each (COV, CSA), the bias of the mean N_U, CSR and θ of this run against the I = 1e-3
run, with a paired 95 % bootstrap interval over the samples (resampled as pairs). Then the bias against
the paper's time scale: this bias compounded with that of I = 1e-3 against I = 2.5e-4, which the
full-size error study measured (../convergence-report/: N_U +0.9 / +1.8 / +2.1 %, θ +1.0 / +1.7 / +1.9 %,
CSR within 0.1 %).

usage: compare_with_i1e-3.py tests.csv ../paper-report/tests.csv out.csv out.json"""
import csv, json, math, sys
import numpy as np

CONVERGENCE = {'nu': {0.1: 0.009, 0.2: 0.018, 0.4: 0.021},  # I = 1e-3 against 2.5e-4, 100 kPa, 8 samples
               'theta': {0.1: 0.010, 0.2: 0.017, 0.4: 0.019},
               'csr': {0.1: 0.0, 0.2: 0.0, 0.4: 0.0}}

def rows(path):
    with open(path) as f:
        return {(float(r['cov']), int(r['realization']), float(r['csa_percent'])): r for r in csv.DictReader(f)}

def value(r, k):
    try:
        x = float(r[k])
    except (KeyError, ValueError):
        return math.nan
    return x

mine, ref = rows(sys.argv[1]), rows(sys.argv[2])
missing = [k for k in mine if k not in ref]
if missing:
    sys.exit(f'{len(missing)} tests of this run are not in the reference, e.g. {missing[0]}')
rng = np.random.default_rng(20261218)

def bias(pairs):
    a = np.array([p[0] for p in pairs]); b = np.array([p[1] for p in pairs])
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    if len(a) < 2:
        return None
    est = a.mean() / b.mean() - 1
    idx = rng.integers(0, len(a), size=(10000, len(a)))
    boot = a[idx].mean(axis=1) / b[idx].mean(axis=1) - 1
    lo, hi = np.percentile(boot, [2.5, 97.5])
    return dict(n=int(len(a)), mean=float(a.mean()), mean_ref=float(b.mean()), bias=float(est),
                lo=float(lo), hi=float(hi), identical=int(np.sum(a == b)))

csas = sorted({k[2] for k in mine}); covs = sorted({k[0] for k in mine})
out_rows, summary = [], {}
for csa in csas:
    for cov in [None] + covs:
        keys = [k for k in mine if k[2] == csa and (cov is None or k[0] == cov)]
        row = {'csa_percent': csa, 'cov': 'all' if cov is None else cov}
        for q in ('nu', 'csr', 'theta'):
            b = bias([(value(mine[k], q), value(ref[k], q)) for k in keys])
            if b is None:
                continue
            conv = CONVERGENCE[q].get(csa, math.nan)
            b['bias_vs_paper_time_scale'] = (1 + b['bias']) * (1 + conv) - 1
            for f, v in b.items():
                row[f'{q}_{f}'] = v
        out_rows.append(row)
        if cov is None:
            summary[str(csa)] = row
with open(sys.argv[3], 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(out_rows[0].keys()))
    w.writeheader()
    for r in out_rows:
        w.writerow({k: (f'{v:.6g}' if isinstance(v, float) else v) for k, v in r.items()})
json.dump(dict(tests=len(mine), by_csa=summary, convergence_bias_of_1e_3=CONVERGENCE), open(sys.argv[4], 'w'), indent=1)

print(f'{len(mine)} tests paired with the I = 1e-3 sweep')
print('| CSA | COV | n | N_U here | N_U at 1e-3 | bias (95 %) | identical | vs paper time scale | CSR bias | θ bias |')
for r in out_rows:
    if 'nu_bias' not in r:
        continue
    pct = lambda x: f'{100 * x:+.1f} %'
    print(f"| {r['csa_percent']} | {r['cov']} | {r['nu_n']} | {r['nu_mean']:.3f} | {r['nu_mean_ref']:.3f} | "
          f"{pct(r['nu_bias'])} ({pct(r['nu_lo'])} to {pct(r['nu_hi'])}) | {r['nu_identical']} | "
          f"{pct(r['nu_bias_vs_paper_time_scale'])} | {pct(r.get('csr_bias', math.nan))} | {pct(r.get('theta_bias', math.nan))} |")
