#!/usr/bin/env python3
"""The layers of the code, read from its includes.

Every `#include "core/..."`, `"wasm/..."` or `"firmware/..."` in core/, wasm/ and firmware/
must point to a file that exists and to a layer at or below the including file's own:

    7  core/cli, firmware      the programs
    6  wasm, core/sweep        the browser's module, many runs as processes
    5  core/run                one run in a folder: its files, their order, their checks
    4  core/rl, core/control   training and evaluation, flying trajectories
    3  core/mdp                the paper's MDP around the simulator
    2  core/sim                the quadrotor
    1  core/nn, core/util, any other core/ folder

  include_layers.py ROOT            fails (exit 1) naming every back edge
  include_layers.py ROOT --graph    also prints the folder graph (README, "Architecture")
  include_layers.py --self-test     checks that a planted back edge is caught
"""
import collections
import os
import re
import sys
import tempfile

LAYERS = [("core/cli", 7), ("firmware", 7), ("wasm", 6), ("core/sweep", 6), ("core/run", 5), ("core/rl", 4),
          ("core/control", 4), ("core/mdp", 3), ("core/sim", 2), ("core/nn", 1)]
OTHER_CORE = 1
SCANNED = ("core", "wasm", "firmware")
SOURCE = re.compile(r"\.(c|h|cpp|hpp)$")
INCLUDE = re.compile(r'^\s*#\s*include\s+"((?:core|wasm|firmware)/[^"]+)"', re.M)


def folder(path):
    """The layer's folder of a repository path: core/rl/td3.hpp -> core/rl, wasm/x.cpp -> wasm."""
    for prefix, _ in LAYERS:
        if path == prefix or path.startswith(prefix + "/"):
            return prefix
    parts = path.split("/")
    return "/".join(parts[:2]) if parts[0] == "core" and len(parts) > 2 else parts[0]


def layer(path):
    prefix = folder(path)
    for name, number in LAYERS:
        if name == prefix:
            return number
    return OTHER_CORE if prefix.startswith("core") else None


def includes(root):
    """(including file, included path) for every project include, paths relative to root."""
    for top in SCANNED:
        for directory, _, names in os.walk(os.path.join(root, top)):
            for name in sorted(names):
                if not SOURCE.search(name):
                    continue
                path = os.path.relpath(os.path.join(directory, name), root).replace(os.sep, "/")
                with open(os.path.join(root, path), encoding="utf-8") as f:
                    for target in INCLUDE.findall(f.read()):
                        yield path, target


def problems(root, edges):
    found = []
    for source, target in edges:
        if not os.path.isfile(os.path.join(root, target)):
            found.append(f"{source}: includes {target}, which does not exist")
        elif layer(target) is None:
            found.append(f"{source}: includes {target}, which is in no layer")
        elif layer(target) > layer(source):
            found.append(f"{source} (layer {layer(source)}) includes {target} (layer {layer(target)}): "
                         "a lower layer must not depend on a higher one")
    return found


def graph(edges):
    """Folder -> folder edges with how many includes make each, highest layer first."""
    counts = collections.Counter((folder(s), folder(t)) for s, t in edges if folder(s) != folder(t))
    lines = []
    for source in sorted({s for s, _ in counts}, key=lambda f: (-(layer(f) or 0), f)):
        targets = sorted(((t, n) for (s, t), n in counts.items() if s == source), key=lambda x: (-(layer(x[0]) or 0), x[0]))
        lines.append(f"{source} ({layer(source)}) -> " + ", ".join(f"{t} ({layer(t)})" for t, _ in targets))
    return "\n".join(lines)


def check(root, show_graph):
    edges = list(includes(root))
    if show_graph:
        print(graph(edges))
    found = problems(root, edges)
    for p in found:
        print(p, file=sys.stderr)
    if not found:
        print(f"{len(edges)} includes, no back edges")
    return 1 if found else 0


def self_test():
    """A tree with one good include and one back edge: the check must name the back edge."""
    with tempfile.TemporaryDirectory() as root:
        files = {"core/rl/td3.hpp": '#include "core/sim/model.hpp"\n',
                 "core/sim/model.hpp": "",
                 "core/sim/bad.hpp": '#include "core/rl/td3.hpp"\n'}
        for path, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(root, path)), exist_ok=True)
            with open(os.path.join(root, path), "w") as f:
                f.write(text)
        found = problems(root, list(includes(root)))
        assert len(found) == 1 and found[0].startswith("core/sim/bad.hpp (layer 2) includes core/rl/td3.hpp"), found
    print("a planted back edge is caught")
    return 0


if __name__ == "__main__":
    if sys.argv[1:] == ["--self-test"]:
        sys.exit(self_test())
    if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
        sys.exit(__doc__)
    sys.exit(check(sys.argv[1], "--graph" in sys.argv[2:]))
