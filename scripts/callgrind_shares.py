#!/usr/bin/env python3
"""Where the octree's cycle goes, from a callgrind profile of
`octoguard_bench SCENARIO_DIR --profile`: inclusive instruction counts of the
functions behind each of the paper's categories, as shares of Monitor::Step.
Prints a Markdown section.   callgrind_shares.py CALLGRIND_OUT"""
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
rows = [
    ("forward kinematics and primitive poses", get("octoguard::Forward") + get("octoguard::Transformed"), "28 %"),
    ("primitive-primitive tests (certified distance)", get("octoguard::ProximityOf"), "27 %"),
    ("primitive-node tests (certified capsule-cell)", get("octoguard::MayIntersectCell"), "13 %"),
    ("neighbour finding", get("octoguard::detail::Octree::Neighbour"), "7 %"),
    ("speed check (displacement per cycle)", get("octoguard::Displacement"), "(none)"),
]
rest = total - sum(r[1] for r in rows)
print("## Where the octree's cycle goes (callgrind)\n")
print("`valgrind --tool=callgrind octoguard_bench scenarios/paper --profile` (the octree over tasks 1-3, twice), "
      "inclusive instruction counts as shares of `Monitor::Step` (%s instructions, %.0f per cycle). Instruction "
      "shares, not time shares: a cache miss costs more than an instruction.\n" % (f"{total:,}", total / 6300))
print("| part of the cycle | share | the paper's share |\n|---|---|---|")
for name, v, paper in rows:
    print(f"| {name} | {100 * v / total:.1f} % | {paper} |")
print(f"| the rest: tree maintenance (update loop, UpdateNbr, splits, merges, location links), pair bookkeeping, bounding-box prefilters | {100 * rest / total:.1f} % | about 25 % |")
