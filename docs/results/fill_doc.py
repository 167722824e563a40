#!/usr/bin/env python3
"""Refresh the tables of docs/EXPERIMENTS.md from the CSVs (make_tables.py) in place.

Usage: docs/results/fill_doc.py   Each table in the document sits after a '<!-- table: NAME -->'
line and ends at the first blank line; the prose around the tables is not touched (reread it after
a rerun: it quotes numbers).
"""
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
doc = os.path.join(here, "..", "EXPERIMENTS.md")
out = subprocess.run([sys.executable, os.path.join(here, "make_tables.py")], check=True,
                     capture_output=True, text=True).stdout
out = out.rstrip("\n") + "\n\n" + subprocess.run(
    [sys.executable, os.path.join(here, "targets.py")], check=True, capture_output=True,
    text=True).stdout
tables = {}
for block in out.strip().split("\n\n"):
    first, _, body = block.partition("\n")
    tables[first.strip()] = first + "\n" + body


def fill(path):
    lines = open(path).read().split("\n")
    result = []
    i = 0
    while i < len(lines):
        line = lines[i]
        key = line.strip()
        if key.startswith("{{table:") and key.endswith("}}"):
            key = "<!-- table: " + key[len("{{table:"):-2] + " -->"
        if key in tables:
            result.extend(tables[key].split("\n"))
            i += 1
            while i < len(lines) and lines[i].startswith("|"):
                i += 1
            continue
        result.append(line)
        i += 1
    open(path, "w").write("\n".join(result))


fill(doc)
# The README's headline table comes from the same run (one source for every number).
fill(os.path.join(here, "..", "..", "README.md"))
