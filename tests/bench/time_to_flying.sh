#!/usr/bin/env bash
# Time to a flying policy, as a user meets it: for each seed, the wall-clock time of the
# command a user types, `rotorlab train --seed N --out DIR` (plus --config FILE), which
# trains until the policy passes the flight check (core/rl/flight_check.hpp) and stops,
# evaluations, checks and the run's files included; then `rotorlab eval --json` on the
# run, which must say it flies. Prints one Markdown row per seed, then the number of
# seeds that flew, the median and slowest time and their ratio. Runs one training at a
# time (each takes both cores), so the times do not disturb each other.
#   tests/bench/time_to_flying.sh [--seeds 1-20] [--config FILE] [--out DIR] [--bin PATH] [-- TRAIN FLAGS...]
set -euo pipefail
cd "$(dirname "$0")/../.."
seeds=1-20 config="" out=runs/time_to_flying bin=build/rotorlab
extra=()
while (($#)); do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "time_to_flying.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ $seeds =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "time_to_flying.sh: --seeds must be FIRST-LAST, got $seeds" >&2; exit 2; }
first=${BASH_REMATCH[1]} last=${BASH_REMATCH[2]}
[ -x "$bin" ] || { echo "time_to_flying.sh: no rotorlab binary at $bin (build first)" >&2; exit 2; }
mkdir -p "$out"
for s in $(seq "$first" "$last"); do
  dir="$out/seed$s"
  rm -rf "$dir"
  t0=$(date +%s.%N)
  "$bin" train --seed "$s" ${config:+--config "$config"} "${extra[@]}" --out "$dir" > "$dir.log" 2>&1
  t1=$(date +%s.%N)
  echo "$t0 $t1" > "$dir.time"
  "$bin" eval --checkpoint "$dir" --json > "$dir.eval.json"
done
python3 - "$out" "$first" "$last" <<'PY'
import json, re, statistics, sys
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
print("| seed | flew at step | time to flying (s, wall) | eval: flies | episode length | hover survival | hover error xy (m) |")
print("|---:|---:|---:|:---:|---:|---:|---:|")
times, flew, steps = [], 0, []
for s in range(first, last + 1):
    t0, t1 = map(float, open(f"{out}/seed{s}.time").read().split())
    e = json.load(open(f"{out}/seed{s}.eval.json"))
    log = open(f"{out}/seed{s}.log").read()
    m = re.search(r"flew at step (\d+)", log)
    step = m.group(1) if m else "did not fly"
    if m: steps.append(int(m.group(1)))
    flew += bool(m) and e["flies"]
    times.append(t1 - t0)
    print(f"| {s} | {step} | {t1 - t0:.2f} | {'yes' if e['flies'] else 'NO'} | {e['episode_length_mean']:.1f} | "
          f"{100 * e['hover_survival']:.1f} % | {e['hover_position_error_xy_m']:.3f} |")
med = statistics.median(times)
print(f"\n{flew}/{len(times)} seeds flew (train stopped there and eval --json agrees); time to flying "
      f"median {med:.2f} s, slowest {max(times):.2f} s ({max(times) / med:.2f}x the median), fastest {min(times):.2f} s; "
      + (f"flew at step median {statistics.median(steps):.0f}, latest {max(steps)}" if steps else "no seed flew"))
PY
