#!/usr/bin/env python3
"""This sweep (the engine with fused multiply-adds, per-candidate pair constants and the batch's sums,
#17 session 12) against the same campaign run by the engine before it (../paper-i-per-csa-report/),
test by test.

The two engines compute the same law with other roundings, so every trajectory, consolidation included,
differs from the last bit on and then diverges as a chaotic DEM test does: the seeds and the particles
are the same, the packings are not. What must not differ is the statistics. For each CSA, and each
(COV, CSA), the ratio of the mean N_U, CSR and θ of this run to the previous one, with a paired 95 %
bootstrap interval over the samples (resampled as pairs); the per-test scatter (median and 90th
percentile of |x/x_prev − 1|); and the spread of each level (the coefficient of variation of N_U
across its samples) in either run. Then the fatigue line of each COV level (k_s, S1 of the per-sample
fits, means) from fatigue_by_cov.csv of both runs.

usage: compare_with_previous_engine.py tests.csv ../paper-i-per-csa-report/tests.csv \
       fatigue_by_cov.csv ../paper-i-per-csa-report/fatigue_by_cov.csv out.csv out.json"""
import csv, json, math, sys
import numpy as np


def rows(path):
    with open(path) as f:
        return {(float(r['cov']), int(r['realization']), float(r['csa_percent'])): r for r in csv.DictReader(f)}


def value(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return math.nan


mine, ref = rows(sys.argv[1]), rows(sys.argv[2])
if set(mine) != set(ref):
    sys.exit(f'the two runs hold different tests: {len(set(mine) ^ set(ref))} unmatched')
rng = np.random.default_rng(20261218)


def compare(pairs):
    a = np.array([p[0] for p in pairs]); b = np.array([p[1] for p in pairs])
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    if len(a) < 2:
        return None
    idx = rng.integers(0, len(a), size=(10000, len(a)))
    boot = a[idx].mean(axis=1) / b[idx].mean(axis=1) - 1
    lo, hi = np.percentile(boot, [2.5, 97.5])
    rel = np.abs(a / b - 1)
    return dict(n=int(len(a)), mean=float(a.mean()), mean_prev=float(b.mean()), bias=float(a.mean() / b.mean() - 1),
                lo=float(lo), hi=float(hi), identical=int(np.sum(a == b)),
                scatter_median=float(np.median(rel)), scatter_p90=float(np.percentile(rel, 90)),
                cov_across_samples=float(a.std(ddof=1) / a.mean()), cov_across_samples_prev=float(b.std(ddof=1) / b.mean()))


csas = sorted({k[2] for k in mine}); covs = sorted({k[0] for k in mine})
out_rows, summary = [], {}
for csa in csas:
    for cov in [None] + covs:
        keys = [k for k in mine if k[2] == csa and (cov is None or k[0] == cov)]
        row = {'csa_percent': csa, 'cov': 'all' if cov is None else cov}
        for q in ('nu', 'csr', 'theta'):
            c = compare([(value(mine[k], q), value(ref[k], q)) for k in keys])
            if c is None:
                continue
            for f, v in c.items():
                row[f'{q}_{f}'] = v
        out_rows.append(row)
        if cov is None:
            summary[str(csa)] = row
with open(sys.argv[5], 'w', newline='') as f:
    w = csv.DictWriter(f, fieldnames=list(out_rows[0].keys()))
    w.writeheader()
    for r in out_rows:
        w.writerow({k: (f'{v:.6g}' if isinstance(v, float) else v) for k, v in r.items()})


def fatigue(path):
    with open(path) as f:
        return {float(r['cov']): r for r in csv.DictReader(f)}


fa, fb = fatigue(sys.argv[3]), fatigue(sys.argv[4])
lines = []
for cov in sorted(fa):
    ra, rb = fa[cov], fb[cov]
    lines.append(dict(cov=cov, ks_mean=value(ra, 'ks_mean'), ks_mean_prev=value(rb, 'ks_mean'),
                      ks_ci=[value(ra, 'ks_ci_lo'), value(ra, 'ks_ci_hi')],
                      ks_ci_prev=[value(rb, 'ks_ci_lo'), value(rb, 'ks_ci_hi')],
                      s1_mean=value(ra, 's1_mean'), s1_mean_prev=value(rb, 's1_mean'),
                      s1_ci=[value(ra, 's1_ci_lo'), value(ra, 's1_ci_hi')],
                      s1_ci_prev=[value(rb, 's1_ci_lo'), value(rb, 's1_ci_hi')]))
json.dump(dict(tests=len(mine), by_csa=summary, fatigue_by_cov=lines), open(sys.argv[6], 'w'), indent=1)

pct = lambda x: f'{100 * x:+.1f} %'
print(f'{len(mine)} tests paired with the previous engine\'s sweep')
print('| CSA | COV | n | N_U here | N_U before | ratio − 1 (95 %) | per-test scatter, median (90 %) | CoV of N_U here / before | CSR | θ |')
for r in out_rows:
    if 'nu_bias' not in r:
        continue
    print(f"| {r['csa_percent']} | {r['cov']} | {r['nu_n']} | {r['nu_mean']:.3f} | {r['nu_mean_prev']:.3f} | "
          f"{pct(r['nu_bias'])} ({pct(r['nu_lo'])} to {pct(r['nu_hi'])}) | "
          f"{100 * r['nu_scatter_median']:.1f} % ({100 * r['nu_scatter_p90']:.1f} %) | "
          f"{r['nu_cov_across_samples']:.3f} / {r['nu_cov_across_samples_prev']:.3f} | "
          f"{pct(r.get('csr_bias', math.nan))} ({pct(r.get('csr_lo', math.nan))} to {pct(r.get('csr_hi', math.nan))}) | "
          f"{pct(r.get('theta_bias', math.nan))} ({pct(r.get('theta_lo', math.nan))} to {pct(r.get('theta_hi', math.nan))}) |")
print('| COV | k_s here (95 %) | k_s before (95 %) | S1 here (95 %) | S1 before (95 %) |')
for l in lines:
    print(f"| {l['cov']} | {l['ks_mean']:.4f} ({l['ks_ci'][0]:.4f}–{l['ks_ci'][1]:.4f}) | {l['ks_mean_prev']:.4f} "
          f"({l['ks_ci_prev'][0]:.4f}–{l['ks_ci_prev'][1]:.4f}) | {l['s1_mean']:.3f} ({l['s1_ci'][0]:.3f}–{l['s1_ci'][1]:.3f}) | "
          f"{l['s1_mean_prev']:.3f} ({l['s1_ci_prev'][0]:.3f}–{l['s1_ci_prev'][1]:.3f}) |")
