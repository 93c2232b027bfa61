#!/usr/bin/env python3
"""Tunes a classical controller's gains for the Crazyflie model by coordinate search.

The objective is flown with `rotorlab track`, on trajectories that are *not* the ones
the comparison table reports (so the table is not fitted to itself): figure eights of
period 4 s and 8 s and a hover from a 60 degree roll, 2 noise seeds each; the cost is
the sum of their RMSEs, 10 m for a crash. Each gain in turn is scaled by 0.7 and 1.4
and the change kept when the cost drops; three rounds. Prints the gains as JSON.

    python3 scripts/tune_gains.py pid [--rotorlab build/rotorlab] > pid.json
"""
import argparse
import json
import subprocess
import sys
import tempfile

TASKS = [["--trajectory", "lissajous:4"], ["--trajectory", "lissajous:8"],
         ["--trajectory", "hover", "--hover-seconds", "5", "--initial-tilt", "60", "--settle", "0"]]


def cost(rotorlab, controller, gains):
    with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
        json.dump(gains, f)
        f.flush()
        total = 0.0
        for task in TASKS:
            out = subprocess.run([rotorlab, "track", "--controller", controller, "--gains", f.name, "--seeds", "2",
                                  "--json"] + task, check=True, capture_output=True, text=True).stdout
            rmse = json.loads(out)["rmse_m"]
            total += 10.0 if rmse is None else rmse
        return total


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("controller", choices=["pid", "geometric", "nonlinear", "indi"])
    parser.add_argument("--rotorlab", default="build/rotorlab")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    gains = json.loads(subprocess.run([args.rotorlab, "track", "--controller", args.controller, "--print-gains"],
                                      check=True, capture_output=True, text=True).stdout)
    best = cost(args.rotorlab, args.controller, gains)
    print(f"start: cost {best:.4f}", file=sys.stderr)
    for round_ in range(args.rounds):
        for key, value in gains.items():
            if isinstance(value, bool) or value == 0:
                continue
            for factor in (0.7, 1.4):
                trial = dict(gains, **{key: value * factor})
                try:
                    c = cost(args.rotorlab, args.controller, trial)
                except subprocess.CalledProcessError:  # gains the loader refuses (e.g. a tilt past 90 deg)
                    continue
                if c < best:
                    best, gains = c, trial
                    value = trial[key]
                    print(f"round {round_ + 1}: {key} -> {value:.4g}, cost {best:.4f}", file=sys.stderr)
    print(json.dumps(gains, indent=2))


if __name__ == "__main__":
    main()
