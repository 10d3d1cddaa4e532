#!/bin/bash
# Particle-steps per second against particle count for the serial engine and the partitioned one on
# 1 and 2 threads, plus the renumbering study (tests/bench/README.md, "Threads and METIS parts").
#
#   bash tests/bench/threads.sh [BINARY]            # default build/sgf-mc; REPEAT=3, SIZES="1 2 3 4 5 7 10"
#
# Each size is the 1000-particle bench packing tiled m×m×m, partitioned by the engine's default rule
# (N / 10,000 parts from 20,000 particles on). Smaller scenes are not partitioned by default; here they
# are cut into 4 parts anyway, to show why the threshold is where it is. Every run prints its JSON; the tables at the end are medians over REPEAT runs. The results of
# one size must not depend on the thread count: the script checks the state hashes.
set -euo pipefail
bin=${1:-build/sgf-mc}
repeat=${REPEAT:-3}
sizes=${SIZES:-"1 2 3 4 5 7 10"}
out=${OUT:-$(mktemp -d)}
mkdir -p "$out"
log="$out/runs.jsonl"
: > "$log"

run() {  # label, args...
  local label=$1
  shift
  "$bin" bench dem --particles 1000 --json "$@" | python3 -c '
import json, sys
j = json.load(sys.stdin); j["label"] = sys.argv[1]; print(json.dumps(j))' "$label" >> "$log"
}

for m in $sizes; do
  n=$((1000 * m * m * m))
  steps=$((15000000 / n))
  [ "$steps" -lt 10 ] && steps=10
  if [ "$n" -ge 20000 ]; then ppp=10000; else ppp=$((n / 4)); fi
  for r in $(seq "$repeat"); do
    run "serial" --tile "$m" --steps "$steps" --particles-per-part 0
    run "parts-1" --tile "$m" --steps "$steps" --particles-per-part "$ppp" --threads 1
    run "parts-2" --tile "$m" --steps "$steps" --particles-per-part "$ppp" --threads 2
  done
  echo "threads.sh: $n particles done" >&2
done
renumber_sizes=${RENUMBER_SIZES:-5 10}
for m in $renumber_sizes; do
  n=$((1000 * m * m * m))
  steps=$((15000000 / n))
  [ "$steps" -lt 10 ] && steps=10
  for r in $(seq "$repeat"); do
    run "random-order" --tile "$m" --steps "$steps" --particles-per-part 0 --shuffle --no-renumber
    run "morton" --tile "$m" --steps "$steps" --particles-per-part 0 --shuffle
    run "metis-parts" --tile "$m" --steps "$steps" --particles-per-part 10000 --threads 1 --shuffle
  done
  echo "threads.sh: renumbering at $n particles done" >&2
done

python3 - "$log" << 'EOF'
import json, statistics, sys
from collections import defaultdict
runs = [json.loads(l) for l in open(sys.argv[1])]
by = defaultdict(list)
for r in runs:
    by[(r["particles"], r["label"])].append(r)
def med(k, key):
    return statistics.median(r[key] for r in by[k])
sizes = sorted({r["particles"] for r in runs if r["label"] in ("serial", "parts-1", "parts-2")})
print("| particles | steps | parts | cut fraction | serial | parts, 1 thread | parts, 2 threads | 2 threads ÷ serial | 2 ÷ 1 thread | partitioning [s] | peak RSS serial / parts [MB] |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for n in sizes:
    s, p1, p2 = (n, "serial"), (n, "parts-1"), (n, "parts-2")
    hashes = {r["state_hash"] for r in by[p1] + by[p2]}
    same = "" if len(hashes) == 1 else " (HASHES DIFFER)"
    print(f"| {n:,} | {by[s][0]['steps']} | {by[p1][0]['parts']} | {med(p1, 'cut_fraction'):.3f} | "
          f"{med(s, 'particle_steps_per_s'):.2e} | {med(p1, 'particle_steps_per_s'):.2e} | "
          f"{med(p2, 'particle_steps_per_s'):.2e} | {med(p2, 'particle_steps_per_s') / med(s, 'particle_steps_per_s'):.2f} | "
          f"{med(p2, 'particle_steps_per_s') / med(p1, 'particle_steps_per_s'):.2f}{same} | "
          f"{med(p1, 'partition_s'):.2f} | {med(s, 'peak_rss_mb'):.0f} / {med(p1, 'peak_rss_mb'):.0f} |")
ren = sorted({r["particles"] for r in runs if r["label"] == "random-order"})
if ren:
    print()
    print("| particles | random order | Morton | METIS parts + Morton (1 thread) | Morton ÷ random | parts ÷ random |")
    print("|---:|---:|---:|---:|---:|---:|")
    for n in ren:
        a, b, c = (med((n, l), "particle_steps_per_s") for l in ("random-order", "morton", "metis-parts"))
        print(f"| {n:,} | {a:.2e} | {b:.2e} | {c:.2e} | {b / a:.2f} | {c / a:.2f} |")
EOF
echo "threads.sh: runs in $log" >&2
