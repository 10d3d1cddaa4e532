#!/usr/bin/env bash
# Every shipped campaign in jobs/examples passes `sgf-mc check` (the full studies are never run in CI,
# so this is what keeps them valid as the schema moves). seismic.yaml is the seismic verb's own file.
# Usage: examples_check_test.sh SGF_MC SOURCE_DIR
set -euo pipefail
sgf=$1 src=$2
n=0
for f in "$src"/jobs/examples/*.yaml; do
  case "$(basename "$f")" in seismic.yaml) continue ;; esac
  if ! "$sgf" check "$f" > /dev/null; then
    echo "examples_check_test: $f fails sgf-mc check" >&2
    exit 1
  fi
  n=$((n + 1))
done
test "$n" -ge 10
echo "examples_check_test: $n campaigns pass sgf-mc check"
