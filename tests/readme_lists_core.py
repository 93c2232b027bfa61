#!/usr/bin/env python3
"""README's architecture section names every file of core/ (`name`, `name.hpp` or
`name.cpp`, a header and its source together); fails naming the files it lacks.

  readme_lists_core.py ROOT
"""
import os
import re
import sys

root = sys.argv[1]
readme = open(os.path.join(root, "README.md"), encoding="utf-8").read()
if "\n## Architecture\n" not in readme:
    sys.exit("README.md has no '## Architecture' section")
architecture = readme.split("\n## Architecture\n", 1)[1].split("\n## ", 1)[0]
missing = []
for directory, _, names in os.walk(os.path.join(root, "core")):
    for name in sorted(names):
        if not re.search(r"\.(hpp|cpp)$", name):
            continue
        stem = name.rsplit(".", 1)[0]
        if not re.search(r"`" + re.escape(stem) + r"(\.(hpp|cpp))?`", architecture):
            missing.append(os.path.relpath(os.path.join(directory, name), root))
for path in missing:
    print(f"README.md, Architecture: {path} is not listed", file=sys.stderr)
sys.exit(1 if missing else 0)
