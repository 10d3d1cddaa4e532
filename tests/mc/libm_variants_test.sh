#!/bin/bash
# The same binary gives the same bits whichever variant of libm glibc picks for the CPU (core/README.md §6):
# one sample of the built-in example (generation, consolidation, two cyclic tests), the engine's bench and
# a bench cut into METIS parts, each run twice: once as this CPU would, once with glibc's FMA and AVX2
# variants masked, as on a CPU without them. Skipped where masking changes nothing (libm_probe sees the
# same bits), e.g. outside glibc or x86.
# Usage: libm_variants_test.sh SGF_MC SOURCE_DIR LIBM_PROBE
set -euo pipefail
sgf=$1 src=$2 probe=$3
mask="glibc.cpu.hwcaps=-AVX2,-FMA"
native=$(env -u GLIBC_TUNABLES "$probe")
masked=$(GLIBC_TUNABLES=$mask "$probe")
if [ "$native" = "$masked" ]; then
  echo "SKIP: GLIBC_TUNABLES=$mask does not change libm's bits here ($native)"
  exit 77
fi
echo "libm with and without the mask: $native, $masked"
strip() {  # the result without its timings
  python3 -c 'import json, re, sys
def drop(v):
    if isinstance(v, dict):
        return {k: drop(x) for k, x in v.items() if not re.search(r"(_s$|per_s|per_cpu|ns_per|rss)", k)}
    if isinstance(v, list):
        return [drop(x) for x in v]
    return v
print(json.dumps(drop(json.load(sys.stdin)), sort_keys=True, indent=1))'
}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for run in native masked; do
  tunables=""
  [ "$run" = masked ] && tunables=$mask
  GLIBC_TUNABLES=$tunables "$sgf" triaxial "$src/jobs/examples/quick.yaml" --cov-index 1 --json --quiet |
    strip > "$work/triaxial-$run.json"
  GLIBC_TUNABLES=$tunables "$sgf" bench dem --particles 400 --steps 1500 --json --quiet |
    strip > "$work/bench-$run.json"
  # METIS (large scenes only) calls libm's log and pow for its balance tolerances: 3 parts of 3200.
  GLIBC_TUNABLES=$tunables "$sgf" bench dem --particles 400 --tile 2 --parts 3 --steps 300 --json --quiet |
    strip > "$work/parts-$run.json"
done
status=0
for what in triaxial bench parts; do
  if ! diff -q "$work/$what-native.json" "$work/$what-masked.json" >/dev/null; then
    echo "FAIL: sgf-mc $what differs with glibc's variants masked:"
    diff "$work/$what-native.json" "$work/$what-masked.json" | head -20
    status=1
  fi
done
[ $status = 0 ] && echo "OK: triaxial, bench and a partitioned bench give the same bits with and without $mask"
exit $status
