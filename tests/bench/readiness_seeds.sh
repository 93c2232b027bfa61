#!/usr/bin/env bash
# The flight readiness table over seeds: trains seeds FIRST..LAST for a fixed length
# (`rotorlab train --seed N --steps 300001`, plus --config FILE if given), flies each with
# `rotorlab eval --readiness --json` (configs/readiness.json, or --conditions FILE) and prints
# one Markdown row per condition with each seed's hover error xy (m, or "fell" when the hover
# survival is under the rule's) and how many seeds pass it, the figure eights' RMSE, then the
# seeds that pass every condition.
# Trained runs are kept in --out and reused.
#   tests/bench/readiness_seeds.sh [--seeds 1-10] [--steps 300001] [--config FILE] [--conditions FILE] [--out DIR] [--bin PATH]
set -euo pipefail
cd "$(dirname "$0")/../.."
seeds=1-10 steps=300001 config="" conditions="" out=runs/readiness_seeds bin=build/rotorlab
while (($#)); do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --conditions) conditions=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    *) echo "readiness_seeds.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ $seeds =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "readiness_seeds.sh: --seeds must be FIRST-LAST, got $seeds" >&2; exit 2; }
[ -x "$bin" ] || { echo "readiness_seeds.sh: no rotorlab binary at $bin (build first)" >&2; exit 2; }
first=${BASH_REMATCH[1]} last=${BASH_REMATCH[2]}
mkdir -p "$out"
for s in $(seq "$first" "$last"); do
  dir="$out/seed$s"
  if [ ! -f "$dir/checkpoint" ]; then
    rm -rf "$dir"
    "$bin" train --seed "$s" --steps "$steps" ${config:+--config "$config"} --out "$dir" > "$dir.log" 2>&1
  fi
  "$bin" eval --checkpoint "$dir" --readiness ${conditions:+--conditions "$conditions"} --json > "$dir/readiness.json"
done
python3 - "$out" "$first" "$last" <<'PY'
import json, sys
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
runs = {s: json.load(open(f"{out}/seed{s}/readiness.json")) for s in range(first, last + 1)}
seeds = list(runs)
rule = runs[seeds[0]]["rule"]
names = [c["name"] for c in runs[seeds[0]]["conditions"]]
print("| condition | " + " | ".join(f"seed {s}" for s in seeds) + " | seeds passing |")
print("|---|" + "---:|" * len(seeds) + "---:|")
for i, name in enumerate(names):
    cells, passing = [], 0
    for s in seeds:
        c = runs[s]["conditions"][i]
        passing += c["passes"]
        fell = c["hover_survival"] < rule["min_hover_survival"]
        cell = f"fell ({100 * c['hover_survival']:.1f} %)" if fell else f"{c['hover_position_error_xy_m']:.3f}"
        cells.append(cell if c["passes"] else f"**{cell}**")
    print(f"| {name} | " + " | ".join(cells) + f" | {passing}/{len(seeds)} |")
for i, f in enumerate(runs[seeds[0]].get("figure_eight", [])):
    cells = []
    for s in seeds:
        g = runs[s]["figure_eight"][i]
        cells.append("lost control" if g["lost_control"] else f"{g['rmse_m']:.3f}")
    print(f"| figure eight, period {f['period_s']:g} s (RMSE, m; no rule) | " + " | ".join(cells) + " | |")
ready = [s for s in seeds if runs[s]["ready"]]
print(f"\nrule: hover survival >= {100 * rule['min_hover_survival']:.0f} %, hover error xy <= {rule['max_hover_error_xy_m']} m "
      f"(bold: fails); seeds that pass every condition: {len(ready)}/{len(seeds)}")
PY
