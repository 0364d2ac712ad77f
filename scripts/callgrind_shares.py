#!/usr/bin/env python3
"""Where the octree's cycle goes, from a callgrind profile of
`octoguard_bench SCENARIO_DIR --profile...`: inclusive instruction counts of
the functions behind each of the paper's categories, as shares of
Monitor::Step. Prints one Markdown table row per category.
   callgrind_shares.py CALLGRIND_OUT CYCLES "WHAT WAS RUN"  (one column)"""
import re
import subprocess
import sys

out = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", sys.argv[1]],
                     capture_output=True, text=True, check=True).stdout
incl = {}
for line in out.splitlines():
    m = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+\S*?:(.*?)(\s+\[.*\])?$", line)
    if not m:
        continue
    name = m.group(2)
    base = re.sub(r"\(.*", "", name).strip()
    incl[base] = incl.get(base, 0) + int(m.group(1).replace(",", ""))

def get(name):
    return incl.get(name, 0)

total = get("octoguard::Monitor::Step")
if total == 0:
    sys.exit("callgrind_shares: Monitor::Step not in the profile")
fk = get("octoguard::Forward") + get("octoguard::Transformed")
pp = get("octoguard::ProximityOf")
pn = get("octoguard::MayIntersectCell")
nb = get("octoguard::detail::Octree::Neighbour")
rows = [
    ("forward kinematics and primitive poses", fk, "28 %"),
    ("primitive-primitive tests (narrow phase)", pp, "27 %"),
    ("primitive-node tests (cell test)", pn, "13 %"),
    ("neighbour finding", nb, "7 %"),
    # Every displacement goes through CoreDisplacement: the index's guard (which
    # the monitor's speed check reads back), a refit's, and the monitor's own
    # for a move the index refused.
    ("speed check (displacement per cycle)",
     get("octoguard::CoreDisplacement") + get("octoguard::Index::StepDisplacement"), "(none)"),
    ("tree maintenance (UpdateObj/UpdateNbr loops, splits, merges, location links)",
     max(0, get("octoguard::detail::Octree::Update") - nb - pn), "(in the rest)"),
    ("pair collection (candidate walk, compatibility, bounding-box prefilter)",
     max(0, get("octoguard::Index::Impl::CollectPairs") - pp), "(in the rest)"),
]
rest = total - sum(r[1] for r in rows)
cycles = int(sys.argv[2])
what = sys.argv[3]
# A column: the title, instructions per cycle, then one share per category.
print(what)
print(f"{total / cycles:,.0f}")
for name, v, paper in rows:
    print(f"{name}\t{100 * v / total:.1f} %\t{paper}")
print(f"the rest (input checks, inflation, bounds, events, carried pairs)\t{100 * rest / total:.1f} %\t"
      f"about 25 % (all of the rest)")
