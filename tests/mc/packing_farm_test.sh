#!/usr/bin/env bash
# Your own samples through the farm (sample.packing): the shipped packing and its LAMMPS export (written by
# `triaxial --export-format lammps`) as a two-file sample.packing list, run on 2 ranks, kept as they
# are. Checks that `check` names both formats, that both tests ran, that the store holds e, p and
# Z before and after for each sample, and that a resume refuses a packing file changed since. Usage: packing_farm_test.sh SGF_MC SOURCE_DIR MPIEXEC
set -euo pipefail
sgf=$1 src=$2 mpiexec=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$src/tests/data/packing-500.txt" "$work/a.txt"
"$sgf" triaxial "$src/tests/data/regression-500.yaml" --export-packing "$work/b.data" --export-format lammps >/dev/null
sed -e 's#packing: packing-500.txt, packing_format: sgf#packing: [a.txt, b.data]#' -e 's#regression-500#own#' \
  "$src/tests/data/regression-500.yaml" > "$work/own.yaml"
"$sgf" check "$work/own.yaml" | tee "$work/check.txt"
grep -q "a.txt (sgf format, detected): 500 particles" "$work/check.txt"
grep -q "b.data (lammps format, detected): 500 particles" "$work/check.txt"
"$mpiexec" -n 2 "$sgf" "$work/own.yaml" --no-summary
"$sgf" status "$work/own.h5" | tee "$work/status.txt"
grep -q "0 failed, 0 pending" "$work/status.txt"
/usr/bin/python3 - "$work/own.h5" <<'PY'
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
c = f["consolidation"]
assert list(c["as_is"][:]) == [1, 1], c["as_is"][:]
for k in ["void_ratio_before", "pressure_before", "coordination_before", "void_ratio", "pressure", "coordination"]:
    assert np.all(np.isfinite(c[k][:])) and np.all(c[k][:] > 0), (k, c[k][:])
assert np.allclose(c["void_ratio"][:], c["void_ratio_before"][:], rtol=1e-12)  # constant volume
assert np.all(np.abs(c["pressure"][:] / 97.1e3 - 1) < 0.05), c["pressure"][:]
assert c["pressure_before"].attrs["units"] in (b"Pa", "Pa")
print("store before/after:", {k: c[k][:].tolist() for k in ["pressure_before", "pressure", "coordination"]})
PY
# A rerun with the same files resumes (nothing left to do); with a changed file it is refused, exit 2.
"$mpiexec" -n 2 "$sgf" "$work/own.yaml" --no-summary
echo "# edited" >> "$work/a.txt"
set +e
"$sgf" "$work/own.yaml" --no-summary 2> "$work/changed.txt"
code=$?
set -e
cat "$work/changed.txt"
test "$code" -eq 2
grep -q "are not the ones the store was made from (their fingerprints differ)" "$work/changed.txt"
echo "own packings through the farm: ok"
