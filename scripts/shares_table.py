#!/usr/bin/env python3
"""Joins the columns callgrind_shares.py printed into one Markdown section.
   shares_table.py COLUMN_FILE..."""
import sys

cols = [open(f).read().strip().splitlines() for f in sys.argv[1:]]
cols = [c for c in cols if len(c) > 2]
if not cols:
    sys.exit(0)
print("## Where the octree's cycle goes (callgrind)\n")
print("Inclusive instruction counts of the functions behind each of the paper's categories, as shares of "
      "`Monitor::Step`, from `valgrind --tool=callgrind octoguard_bench scenarios/paper --profile...` (the octree "
      "alone; the trace reading and set-up are outside `Step`). Instruction shares, not time shares: a cache miss "
      "costs more than an instruction.\n")
print("| part of the cycle | " + " | ".join(c[0] for c in cols) + " | the paper's share |")
print("|---|" + "---|" * (len(cols) + 1))
print("| instructions per cycle | " + " | ".join(c[1] for c in cols) + " | - |")
for i in range(2, len(cols[0])):
    parts = [c[i].split("\t") for c in cols]
    print(f"| {parts[0][0]} | " + " | ".join(p[1] for p in parts) + f" | {parts[0][2]} |")
