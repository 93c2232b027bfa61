#!/usr/bin/env bash
# The recipe's seed table: trains seeds FIRST..LAST with the shipped command for a fixed
# length (`rotorlab train --seed N --steps 300001`, the budget a run that stops once it
# flies has; --steps S for another, plus --config FILE if given), evaluates each with
# `rotorlab eval --json` (256 episodes and the 20 s hover test, under the paper's
# conditions) and prints one Markdown row per seed and the summary the recipe issue asks
# for. Runs JOBS trainings at once (each takes two threads for the twin critics).
# --model NAME|FILE trains another airframe (`train --model`); --perturb S adds
# `eval --perturb S` (32 perturbed models) and its hover survival column.
#   tests/bench/recipe_seeds.sh [--seeds 1-20] [--jobs 1] [--steps 300001] [--config FILE] [--model NAME] [--perturb S] [--out DIR] [--bin PATH]
set -euo pipefail
cd "$(dirname "$0")/../.."
seeds=1-20 jobs=1 steps=300001 config="" model="" perturb="" out=runs/recipe_seeds bin=build/rotorlab
while (($#)); do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --model) model=$2; shift 2 ;;
    --perturb) perturb=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    *) echo "recipe_seeds.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ $seeds =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "recipe_seeds.sh: --seeds must be FIRST-LAST, got $seeds" >&2; exit 2; }
[ -x "$bin" ] || { echo "recipe_seeds.sh: no rotorlab binary at $bin (build first)" >&2; exit 2; }
mkdir -p "$out"
export bin out steps config model perturb
one() {
  local dir="$out/seed$1"
  [ -f "$dir/eval.json" ] && return 0
  rm -rf "$dir"
  "$bin" train --seed "$1" --steps "$steps" ${config:+--config "$config"} ${model:+--model "$model"} --out "$dir" > "$dir.log" 2>&1
  "$bin" eval --checkpoint "$dir" --json ${perturb:+--perturb "$perturb"} > "$dir/eval.json.tmp" && mv "$dir/eval.json.tmp" "$dir/eval.json"
}
export -f one
seq "${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}" | xargs -P "$jobs" -I{} bash -c 'one {}'
python3 - "$out" "${BASH_REMATCH[1]}" "${BASH_REMATCH[2]}" <<'PY'
import json, sys, statistics
out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rows = [(s, json.load(open(f"{out}/seed{s}/eval.json"))) for s in range(first, last + 1)]
perturbed = all("perturbed" in e for _, e in rows)
extra = lambda e: f" {100 * e['perturbed'][0]['hover_survival']:.1f} % |" if perturbed else ""
print("| seed | episode length | hover survival | hover error xy (m) | hover error 3-D (m) |" +
      (f" hover survival, perturbed {rows[0][1]['perturbed'][0]['spread']:g} |" if perturbed else ""))
print("|---:|---:|---:|---:|---:|" + ("---:|" if perturbed else ""))
for s, e in rows:
    print(f"| {s} | {e['episode_length_mean']:.1f} | {100 * e['hover_survival']:.1f} % | "
          f"{e['hover_position_error_xy_m']:.3f} | {e['hover_position_error_m']:.3f} |" + extra(e))
L = [e["episode_length_mean"] for _, e in rows]
H = [e["hover_survival"] for _, e in rows]
X = [e["hover_position_error_xy_m"] for _, e in rows]
P = [e["hover_position_error_m"] for _, e in rows]
print(f"\n{len(rows)} seeds: episode length min {min(L):.1f} mean {statistics.mean(L):.1f}; "
      f"hover survival min {100 * min(H):.1f} %; hover error xy mean {statistics.mean(X):.3f} m, "
      f"worst {max(X):.3f} m; 3-D mean {statistics.mean(P):.3f} m")
print(f"seeds with length >= 480: {sum(l >= 480 for l in L)}/{len(L)}; with hover survival >= 99 %: "
      f"{sum(h >= 0.99 for h in H)}/{len(H)}")
if perturbed:
    Q = [e["perturbed"][0]["hover_survival"] for _, e in rows]
    print(f"perturbed hover survival min {100 * min(Q):.1f} % mean {100 * statistics.mean(Q):.1f} %; "
          f"seeds >= 95 %: {sum(q >= 0.95 for q in Q)}/{len(Q)}")
PY
