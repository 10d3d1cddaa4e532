#!/usr/bin/env python3
"""Each test of this fraction against the same test (COV value, realization, CSA) of the whole sweep
(../paper-report/tests.csv): the fraction's seeds are the sweep's first realizations of each level.
Prints how many agree bit for bit in N_U and CSR, and the largest difference."""
import csv, sys

def rows(path):
    with open(path) as f:
        return {(r['cov'], r['realization'], r['csa_percent']): r for r in csv.DictReader(f)}

mine, full = rows(sys.argv[1]), rows(sys.argv[2])
same = differ = 0
worst = 0.0
for key, r in sorted(mine.items()):
    f = full.get(key)
    if f is None:
        print('missing in the full sweep:', key)
        continue
    if r['nu'] == f['nu'] and r['csr'] == f['csr']:
        same += 1
    else:
        differ += 1
        worst = max(worst, abs(float(r['nu']) - float(f['nu'])) / float(f['nu']))
print(f'{same} of {len(mine)} tests agree with the whole sweep in N_U and CSR to every printed digit; '
      f'{differ} differ (largest relative N_U difference {worst:.3g})')
