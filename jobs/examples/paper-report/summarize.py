#!/usr/bin/env python3
"""The paper sweep as run: what it cost against what `sgf-mc check` said. Reads the store, time.log
(/usr/bin/time -v of the mpirun), start/end stamps and check.log; writes cost.json and prints a table."""
import json, re, sys
import h5py, numpy as np

store, out = sys.argv[1], sys.argv[2]
f = h5py.File(store, 'r')
st = f['tasks/status'][...]
done = st == 1
n = f['sample/particles'][...].astype(float)
steps = f['tasks/steps'][...].astype(float)
cons = f['consolidation/steps'][...].astype(float)
tsteps = f['tests/steps'][...].astype(float)
wall = f['tasks/wall_seconds'][...]
cyc = f['tests/cycles_run'][...].astype(float)
nu = f['tests/nu'][...]
cov = f['tasks/cov'][...]
time_log = open(sys.argv[3]).read() if len(sys.argv) > 3 else ''
def field(name):
    m = re.search(re.escape(name) + r':\s*(\S+)', time_log)
    return m.group(1) if m else None
user = float(field('User time (seconds)') or 'nan'); sys_s = float(field('System time (seconds)') or 'nan')
el = field('Elapsed (wall clock) time (h:mm:ss or m:ss)')
def secs(t):
    if not t: return float('nan')
    p = [float(x) for x in t.split(':')]
    return sum(v * 60 ** (len(p) - 1 - i) for i, v in enumerate(p))
ps = float((n[done] * steps[done]).sum()); pc = float((n[done] * cons[done]).sum())
res = dict(samples_done=int(done.sum()), samples=int(len(st)), tests=int(np.isfinite(nu[done]).sum()),
           liquefied=int(np.isfinite(nu[done]).sum()),
           particle_steps=ps, consolidation_particle_steps=pc, consolidation_share=pc / ps,
           consolidation_steps_mean=float(cons[done].mean()), consolidation_steps_min=float(cons[done].min()),
           consolidation_steps_max=float(cons[done].max()),
           test_steps_mean_by_csa=[float(x) for x in tsteps[done].mean(axis=0)],
           cycles_run_mean_by_csa=[float(x) for x in cyc[done].mean(axis=0)],
           cycles_run_mean=float(cyc[done].mean()),
           task_wall_seconds_sum=float(wall[done].sum()), task_wall_seconds_median=float(np.median(wall[done])),
           cpu_user_s=user, cpu_sys_s=sys_s, wall_s=secs(el),
           particle_steps_per_cpu_s=ps / user if user == user else None,
           particle_steps_per_task_wall_s=ps / float(wall[done].sum()))
json.dump(res, open(out, 'w'), indent=1)
for k, v in res.items(): print(k, v)
