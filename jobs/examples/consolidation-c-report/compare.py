#!/usr/bin/env python3
"""A candidate setting against the reference, realization by realization, from the two stores and their
`sgf-mc analyze` tests.csv: the candidate's COV-0 realizations against the same realizations (the same
seeds: PSD, radii and cloud) of the reference. Per CSA, the relative bias of the mean N_U, CSR and θ
with an unpaired and a paired 95 % interval, and the reference's Monte Carlo standard error; the
consolidation's steps and state. Writes OUT.csv and OUT.json.
usage: compare.py REF.h5 REF_tests.csv CAND.h5 CAND_tests.csv OUT"""
import csv, json, sys
import h5py, numpy as np
from scipy import stats

ref_h5, ref_csv, cand_h5, cand_csv, out = sys.argv[1:6]

def tests(path):
    t = {}
    for r in csv.DictReader(open(path)):
        if float(r['cov']) != 0: continue
        key = (int(r['realization']), float(r['csa_percent']))
        theta = float(r['theta']) if r['theta_identifiable'] == '1' else float('nan')
        t[key] = dict(nu=float(r['nu']), csr=float(r['csr']), theta=theta)
    return t

def consolidation(path):
    f = h5py.File(path, 'r')
    sel = (f['tasks/cov'][...] == 0) & (f['tasks/status'][...] == 1)
    real = f['tasks/realization'][...][sel]
    d = {k: dict(zip(real, f['consolidation/' + k][...][sel])) for k in
         ('steps', 'void_ratio', 'pressure', 'coordination', 'friction_at_target_deg', 'friction_steps', 'void_ratio_initial')}
    d['task_steps'] = dict(zip(real, f['tasks/steps'][...][sel]))
    d['wall_seconds'] = dict(zip(real, f['tasks/wall_seconds'][...][sel]))
    return d

def mean_ci(x):
    x = np.asarray(x, float); x = x[np.isfinite(x)]
    h = stats.t.ppf(0.975, len(x) - 1) * x.std(ddof=1) / np.sqrt(len(x))
    return x.mean(), h, len(x)

R, C = tests(ref_csv), tests(cand_csv)
common = sorted(set(R) & set(C))
csas = sorted({k[1] for k in common})
rows = []
for q in ('nu', 'csr', 'theta'):
    for csa in csas:
        keys = [k for k in common if k[1] == csa and np.isfinite(R[k][q]) and np.isfinite(C[k][q])]
        a = np.array([R[k][q] for k in keys]); b = np.array([C[k][q] for k in keys])
        ma, ha, na = mean_ci(a); mb, hb, nb = mean_ci(b)
        bias = mb / ma - 1
        se = np.hypot(a.std(ddof=1) / np.sqrt(na) / ma, b.std(ddof=1) / np.sqrt(nb) / ma)
        t = stats.t.ppf(0.975, na + nb - 2)
        d = b / a - 1; md, hd, _ = mean_ci(d)
        rows.append(dict(quantity=q, csa_percent=csa, pairs=len(keys), ref_mean=ma, cand_mean=mb, bias=bias,
                         bias_lo=bias - t * se, bias_hi=bias + t * se, paired_mean_ratio_minus_1=md,
                         paired_lo=md - hd, paired_hi=md + hd, correlation=float(np.corrcoef(a, b)[0, 1]),
                         ref_standard_error=a.std(ddof=1) / np.sqrt(na) / ma,
                         tolerance=max(0.05, a.std(ddof=1) / np.sqrt(na) / ma),
                         within=bool(abs(bias) <= max(0.05, a.std(ddof=1) / np.sqrt(na) / ma))))
cr, cc = consolidation(ref_h5), consolidation(cand_h5)
reals = sorted(set(cr['steps']) & set(cc['steps']))
cons = {}
for k in cr:
    a = np.array([cr[k][r] for r in reals], float); b = np.array([cc[k][r] for r in reals], float)
    cons[k] = dict(ref_mean=a.mean(), cand_mean=b.mean(), ratio=b.mean() / a.mean(), ref_sd=a.std(ddof=1), cand_sd=b.std(ddof=1))
with open(out + '.csv', 'w', newline='') as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0])); w.writeheader(); w.writerows(rows)
json.dump(dict(realizations=len(reals), tests=rows, consolidation=cons), open(out + '.json', 'w'), indent=1, default=float)
for r in rows:
    print('{quantity:5} {csa_percent}: ref {ref_mean:.4g} cand {cand_mean:.4g} bias {bias:+.2%} [{bias_lo:+.2%}, {bias_hi:+.2%}] '
          'paired {paired_mean_ratio_minus_1:+.2%} [{paired_lo:+.2%}, {paired_hi:+.2%}] r {correlation:.2f} '
          'ref SE {ref_standard_error:.2%} n {pairs} within {within}'.format(**r))
for k, v in cons.items():
    print('{:24} ref {:.5g} ± {:.3g}  cand {:.5g} ± {:.3g}  ratio {:.3f}'.format(k, v['ref_mean'], v['ref_sd'], v['cand_mean'], v['cand_sd'], v['ratio']))
