#!/usr/bin/env bash
# Partitioned samples end to end: a campaign whose samples are cut into 3 METIS parts, run as 1 rank bound to
# 2 cores (2 threads per task, `mpirun --map-by slot:PE=2`, as the job scripts do with SGF_THREADS)
# and as 2 ranks of 1 thread. The stores must agree in every dataset but the wall times and the rank
# count. Also `sgf-mc check --layout`. The runs are skipped (77) on a machine with fewer than 2 CPUs. Usage: threads_farm_test.sh SGF_MC MPIEXEC
set -euo pipefail
sgf=$1 mpiexec=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/parts.yaml" << 'YAML'
schema: 1
campaign: {name: parts, seed: 11}
material: {file: ottawa_f65}
sample: {cov: [0], realizations: 2, particles: 300}
consolidation: {sigma0_kPa: 100, e0: 0.608}
test: {csa_percent: [0.4], max_cycles: 4, time_scaling: frequency, target_inertial_number: 5.0e-3}
numerics: {inertial_limit: 1.0e-2, particles_per_part: 100}
checkpoint: {interval_s: 0}
YAML
# The job scripts' layout from the plan: 2 tasks of 3 parts on 8 cores are 2 ranks x 3 threads; on
# 2 cores, or for a campaign of small samples, one rank per core.
test "$("$sgf" check "$work/parts.yaml" --layout 8)" = "2 3"
test "$("$sgf" check "$work/parts.yaml" --layout 2)" = "2 1"
sed 's/particles_per_part: 100/particles_per_part: 1000/' "$work/parts.yaml" > "$work/small.yaml"
test "$("$sgf" check "$work/small.yaml" --layout 8)" = "8 1"
if [ "$(nproc)" -lt 2 ]; then echo "threads_farm_test: fewer than 2 CPUs: the runs are skipped"; exit 77; fi
"$mpiexec" -n 1 --map-by slot:PE=2 "$sgf" "$work/parts.yaml" --output "$work/threads.h5" --no-summary \
  2> "$work/threads.err"
cat "$work/threads.err"
grep -q "runs each task on 2 threads over 3 parts" "$work/threads.err"
"$mpiexec" -n 2 "$sgf" "$work/parts.yaml" --output "$work/ranks.h5" --no-summary 2> "$work/ranks.err"
cat "$work/ranks.err"
grep -q "runs each task on 1 thread over 3 parts" "$work/ranks.err"
/usr/bin/python3 - "$work/threads.h5" "$work/ranks.h5" << 'PY'
import sys
import h5py
import numpy as np
def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    return out
a, b = datasets(sys.argv[1]), datasets(sys.argv[2])
assert a.keys() == b.keys(), (sorted(a.keys() ^ b.keys()))
skip = {"run/ranks", "tasks/wall_seconds", "tests/wall_seconds", "tasks/checksum"}  # the checksums cover the wall times
differ = [k for k in a if k not in skip and not np.array_equal(a[k], b[k])]
assert not differ, f"datasets differ between 1 rank x 2 threads and 2 ranks x 1 thread: {differ}"
assert "tests/nu" in a or any(k.startswith("tests/") for k in a), sorted(a)
print(f"threads_farm_test: {len(a)} datasets identical (but wall times and ranks)")
PY
