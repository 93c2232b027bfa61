#!/usr/bin/env python3
"""Every relative link in README.md, docs/*.md and firmware/README.md leads somewhere: the
file exists and, where the link names a #section of a Markdown file, that file has a
heading with GitHub's anchor for it. Fails naming each link that does not.

  docs_links.py ROOT
"""
import glob
import os
import re
import sys


def slug(heading):
    # GitHub's anchors: lower case, punctuation dropped (not - or _), spaces to hyphens.
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def markdown_lines(path):
    """The file's lines outside fenced code blocks."""
    fenced = False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced:
            yield line


def anchors(path):
    found, seen = set(), {}
    for line in markdown_lines(path):
        m = re.match(r"^(#{1,6})\s+(.*)", line)
        if m:
            s = slug(m.group(2))
            n = seen.get(s, 0)
            seen[s] = n + 1
            found.add(s if n == 0 else f"{s}-{n}")
    return found


root = sys.argv[1]
files = [os.path.join(root, "README.md"), os.path.join(root, "firmware", "README.md")]
files += sorted(glob.glob(os.path.join(root, "docs", "*.md")))
bad = []
for f in files:
    for line in markdown_lines(f):
        if line.startswith("    "):  # an indented code block
            continue
        for target in re.findall(r"\]\(([^)\s]+)\)", line):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, mailto: ...
                continue
            path, _, fragment = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(f), path)) if path else f
            where = os.path.relpath(f, root)
            if not os.path.exists(dest):
                bad.append(f"{where}: {target}: no such file")
            elif fragment and dest.endswith(".md") and fragment not in anchors(dest):
                bad.append(f"{where}: {target}: no such section in {os.path.relpath(dest, root)}")
for b in bad:
    print(b, file=sys.stderr)
sys.exit(1 if bad else 0)
