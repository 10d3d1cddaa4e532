#!/usr/bin/env bash
# `sgf-mc seismic` on the farm: jobs/examples/seismic.yaml cut to 2 realizations (8 runs, longest
# first) on 1 rank and on 2 ranks writes the same files, byte for byte, but the wall times of runs.csv;
# the printed summary agrees; stderr has a line per run and the farm's progress line.
# Usage: seismic_farm_test.sh SGF_MC SOURCE_DIR MPIEXEC
set -euo pipefail
sgf=$1 src=$2 mpiexec=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for n in 1 2; do
  "$mpiexec" -n $n --oversubscribe "$sgf" seismic "$src/jobs/examples/seismic.yaml" --realizations 2 \
    --out "$work/out-$n" > "$work/out-$n.txt" 2> "$work/err-$n.txt" || { cat "$work/err-$n.txt"; exit 1; }
  test "$(grep -c '^sgf-mc: seismic: \[[0-9]/8\] .* on rank [0-9]: done (' "$work/err-$n.txt")" = 8
  grep -q '^sgf-mc: 8/8 done, 0 failed, .* elapsed ' "$work/err-$n.txt"
done
grep -q 'on rank 1: done' "$work/err-2.txt"  # the worker ran some
# The printed summary too (the lines that name the rank count aside).
diff <(grep -v ' ranks\?$' "$work/out-1.txt") <(grep -v ' ranks\?$' "$work/out-2.txt")
/usr/bin/python3 - "$work/out-1" "$work/out-2" << 'PY'
import csv, filecmp, os, sys
a, b = sys.argv[1], sys.argv[2]
def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)
assert files(a) == files(b), (files(a), files(b))
assert len(files(a)) > 10, files(a)
def runs(path):
    rows = list(csv.reader(open(path)))
    wall = rows[0].index("wall_s")
    return [r[:wall] + r[wall + 1:] for r in rows]
for f in files(a):
    if f == "runs.csv":
        assert runs(os.path.join(a, f)) == runs(os.path.join(b, f)), f
        assert len(runs(os.path.join(a, f))) == 9
    else:
        assert filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False), f
print("seismic_farm_test: %d files agree" % len(files(a)))
PY
