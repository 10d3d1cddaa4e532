#!/usr/bin/env bash
# Side-by-side throughput of sgf-mc, YADE and LAMMPS on the same packing (tests/bench/README.md,
# "Side by side with YADE and LAMMPS"). Builds nothing. Usage:
#
#   bash tests/bench/compare/compare.sh [SGF_MC_BINARY [N [STEPS]]]
#
# defaults: build/sgf-mc (relative to the repository root), N = 3000, STEPS = 10000.
# Environment: REPEAT (3) runs of each code, WARMUP (200) untimed steps for YADE and LAMMPS before
# the timed ones, CORE (0) the core every run is pinned to with taskset, OUT (a new temporary
# directory) where packings, inputs, logs and JSON go, YADE (yade), LMP (lmp).
#
# Every code runs alone (sequentially, interleaved ours → YADE → LAMMPS, REPEAT times), one thread,
# OMP_NUM_THREADS=1, one MPI rank. The packing is the one our bench prepares (same seed every run:
# the script checks that every run of ours exported the identical file) and the others read.
# Prints a Markdown table of medians. Needs python3 for the small conversions and the summary.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
bin="${1:-build/sgf-mc}"
[[ "$bin" = /* ]] || bin="$root/$bin"
n="${2:-3000}"
steps="${3:-10000}"
repeat="${REPEAT:-3}"
warmup="${WARMUP:-200}"
core="${CORE:-0}"
out="${OUT:-$(mktemp -d /tmp/sgf-compare.XXXXXX)}"
yade_cmd="${YADE:-yade}"
lmp_cmd="${LMP:-lmp}"
mkdir -p "$out"

die() { echo "compare.sh: $*" >&2; exit 2; }
[[ -x "$bin" ]] || die "no sgf-mc binary at $bin (build it first, e.g. cmake --build build --target sgf-mc)"
command -v python3 >/dev/null || die "python3 is needed"
have_yade=1; command -v "$yade_cmd" >/dev/null || { have_yade=0; echo "compare.sh: $yade_cmd not found, YADE skipped (apt-get install yade)" >&2; }
have_lmp=1; command -v "$lmp_cmd" >/dev/null || { have_lmp=0; echo "compare.sh: $lmp_cmd not found, LAMMPS skipped (apt-get install lammps)" >&2; }

pin=()
if command -v taskset >/dev/null; then pin=(taskset -c "$core"); else echo "compare.sh: no taskset, runs are not pinned" >&2; fi
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

echo "compare.sh: N=$n steps=$steps warmup=$warmup repeat=$repeat core=$core out=$out" >&2
echo "compare.sh: load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2

# timed FILE CMD...: runs CMD, writing "wall user sys" of the whole process to FILE, so that the
# summary can show which share of its core each run got (the machine may be shared: a share well
# below 100 % means the wall-clock numbers of that run are pessimistic).
timed() {
  local file="$1"; shift
  local TIMEFORMAT='%R %U %S'
  { time "$@" 2>&3 ; } 3>&2 2> "$file"
}

run_ours() {  # $1 = run index
  timed "$out/ours.$1.time" "${pin[@]}" "$bin" bench dem --particles "$n" --steps "$steps" --json \
    --export-packing "$out/packing.$1.txt" > "$out/ours.$1.json"
  cmp -s "$out/packing.txt" "$out/packing.$1.txt" || die "run $1 of sgf-mc exported a different packing"
}

run_yade() {
  timed "$out/yade.$1.time" "${pin[@]}" "$yade_cmd" -j1 -n -x "$here/yade_cyclic.py" "$out/packing.txt" --dt "$dt" \
    --steps "$steps" --warmup "$warmup" --json-out "$out/yade.$1.json" > "$out/yade.$1.log" 2>&1 \
    || { tail -20 "$out/yade.$1.log" >&2; die "YADE failed (log: $out/yade.$1.log)"; }
}

run_lammps() {
  timed "$out/lammps.$1.time" "${pin[@]}" "$lmp_cmd" -in "$here/lammps_cyclic.in" -var data "$out/packing.lammps.data" \
    -var coeffs "$out/packing.lammps.coeffs" -var steps "$steps" -var warmup "$warmup" \
    -log "$out/lammps.$1.log" -screen none \
    || { tail -20 "$out/lammps.$1.log" >&2; die "LAMMPS failed (log: $out/lammps.$1.log)"; }
  # The timed run is the second "Loop time" line (warm-up first, the contact count's run 0 last).
  python3 - "$out/lammps.$1.log" "$out/lammps.$1.json" "$steps" <<'PY'
import json, re, sys
log, dst, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
text = open(log).read()
loops = re.findall(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
timed = [l for l in loops if int(l[2]) == steps][-1]
wall, procs, atoms = float(timed[0]), int(timed[1]), int(timed[3])
# "NN.N% CPU use with 1 MPI tasks" follows each Loop time line: the share of the core of the timed run
after = text[text.index("Loop time of " + timed[0]):]
share = re.search(r"([\d.]+)% CPU use", after)
# the log echoes the print command too: take the line with numbers
m = re.findall(r"^SGF_LAMMPS_RESULT contacts_per_particle ([-+.\deE]+) p_Pa ([-+.\deE]+)", text, re.M)[-1]
ver = re.search(r"^LAMMPS \((.*)\)", text, re.M)
json.dump({"code": "lammps", "version": ver.group(1) if ver else "?", "particles": atoms,
           "steps": steps, "wall_s": wall, "procs": procs,
           "particle_steps_per_s": atoms * steps / wall,
           "contacts_per_particle": float(m[0]), "p_Pa": float(m[1]),
           "core_share": float(share.group(1)) / 100 if share else None}, open(dst, "w"))
PY
}

# A one-step run of ours first: it exports the packing everybody uses, and its CPU time (start-up,
# packing preparation, export) is subtracted from the timed runs' to give the share of the core
# that our timed steps got (the bench's JSON has their wall time only).
echo "compare.sh: preparing the packing (sgf-mc, 1 step)" >&2
timed "$out/ours.base.time" "${pin[@]}" "$bin" bench dem --particles "$n" --steps 1 --json \
  --export-packing "$out/packing.1.txt" > "$out/ours.base.json"
cp "$out/packing.1.txt" "$out/packing.txt"

for r in $(seq 1 "$repeat"); do
  echo "compare.sh: run $r/$repeat: sgf-mc" >&2
  run_ours "$r"
  if [[ "$r" == 1 ]]; then
    dt="$(python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["time_step_s"]))' "$out/ours.1.json")"
    if [[ "$have_lmp" == 1 ]]; then
      python3 "$here/packing_to_lammps.py" "$out/packing.txt" --dt "$dt" \
        --data "$out/packing.lammps.data" --coeffs "$out/packing.lammps.coeffs"
    fi
  fi
  if [[ "$have_yade" == 1 ]]; then echo "compare.sh: run $r/$repeat: YADE" >&2; run_yade "$r"; fi
  if [[ "$have_lmp" == 1 ]]; then echo "compare.sh: run $r/$repeat: LAMMPS" >&2; run_lammps "$r"; fi
done
echo "compare.sh: load average after: $(cut -d' ' -f1-3 /proc/loadavg)" >&2

ours_version="$("$bin" --version 2>/dev/null | head -1 || echo sgf-mc)"
python3 - "$out" "$repeat" "$ours_version" <<'PY'
import json, os, statistics, sys
out, repeat, ours_version = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def load(code):
    runs = []
    for r in range(1, repeat + 1):
        p = os.path.join(out, f"{code}.{r}.json")
        if os.path.exists(p):
            run = json.load(open(p))
            t = os.path.join(out, f"{code}.{r}.time")
            if "cpu_s" in run:  # YADE: CPU time of the timed steps
                run["core_share"] = run["cpu_s"] / run["wall_s"]
            elif run.get("core_share") is None and os.path.exists(t):  # ours: minus the 1-step run
                cpu = lambda f: sum(float(x) for x in open(f).read().split()[-2:])
                run["core_share"] = (cpu(t) - cpu(os.path.join(out, "ours.base.time"))) / run["wall_s"]
            runs.append(run)
    return runs

codes = [("ours", "sgf-mc", ours_version), ("yade", "YADE", None), ("lammps", "LAMMPS", None)]
targets = {"yade": "≥ 10", "lammps": "≥ 2"}
data = {c: load(c) for c, _, _ in codes}
med = lambda runs, f: statistics.median(f(r) for r in runs)
wall_rate = lambda r: r["particle_steps_per_s"]
cpu_rate = lambda r: r["particle_steps_per_s"] / r["core_share"] if r.get("core_share") else float("nan")
ours_wall, ours_cpu = med(data["ours"], wall_rate), med(data["ours"], cpu_rate)
first = data["ours"][0]
print(f"N = {first['particles']}, {first['steps']} timed steps, Δt = {first['time_step_s']:.6g} s, "
      f"solid fraction {first['solid_fraction']:.3f}, one core each, medians of {repeat} runs\n")
print("| code | version | particle-steps/s (median) | all runs | ours ÷ this | target "
      "| per CPU-second (median) | ours ÷ this, CPU | contacts/particle | p [kPa] | core share |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for code, name, ver in codes:
    runs = data[code]
    if not runs:
        continue
    w, c = med(runs, wall_rate), med(runs, cpu_rate)
    z = med(runs, lambda r: r["contacts_per_particle"])
    p = med(runs, lambda r: r["p_Pa"]) / 1e3
    share = min(r.get("core_share") or float("nan") for r in runs)
    ours_code = code == "ours"
    print(f"| {name} | {ver or runs[0].get('version', '?')} | {w:.3g} | "
          f"{', '.join(f'{wall_rate(r):.3g}' for r in runs)} | {'1' if ours_code else f'{ours_wall / w:.2f}'} | "
          f"{targets.get(code, '')} | {c:.3g} | {'1' if ours_code else f'{ours_cpu / c:.2f}'} | "
          f"{z:.2f} | {p:.1f} | ≥ {100 * share:.0f} % |")
print("\nper CPU-second: particle-steps per second of CPU time of the timed steps (wall rate ÷ core share).")
print("core share: CPU time over wall time of the timed steps, the lowest of the runs; well below 100 % "
      "means the machine was busy and the wall-clock numbers of that code are pessimistic. YADE: "
      "process_time; LAMMPS: its \"% CPU use\"; sgf-mc: CPU time of the run minus that of a 1-step run.")
PY
