#!/usr/bin/env python3
"""Memory of `octoguard run` (and `interpolate`) against trace length.

Generates traces of the paper's task 3 padded to about 1 MB, 100 MB and 1 GB
with `octoguard interpolate --cycles`, replays each with `octoguard run -q`,
and records each process's peak resident set size (GNU time). Writes a
Markdown section to stdout; scripts/bench.sh puts it into docs/benchmarks.md.
    scripts/bench_memory.py OCTOGUARD WORKDIR [--quick]
"""
import os
import subprocess
import sys
import time

og, work = sys.argv[1], sys.argv[2]
quick = "--quick" in sys.argv
scene = "scenarios/paper/scene.json"
waypoints = "scenarios/paper/task3.waypoints.csv"
sizes = [(1 << 20, "1 MB"), (10 << 20, "10 MB")] if quick else [(1 << 20, "1 MB"), (100 << 20, "100 MB"), (1 << 30, "1 GB")]
os.makedirs(work, exist_ok=True)


def measured(cmd):
    """Runs cmd under GNU time; returns (exit code, peak RSS in MiB, seconds).
    (wait4 from Python would count the forked interpreter's pages too.)"""
    start = time.monotonic()
    p = subprocess.run(["/usr/bin/time", "-f", "maxrss_kb=%M"] + cmd, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    kb = [l for l in p.stderr.splitlines() if l.startswith("maxrss_kb=")]
    if not kb:
        sys.exit("bench_memory: /usr/bin/time gave no maximum RSS: " + p.stderr[-500:])
    return p.returncode, int(kb[-1].split("=")[1]) / 1024.0, time.monotonic() - start


rows = []
probe = os.path.join(work, "probe.csv")
subprocess.run([og, "interpolate", scene, waypoints, "-o", probe, "--cycles", "20000"], check=True,
               stdout=subprocess.DEVNULL)
bytes_per_row = os.path.getsize(probe) / 20000.0
os.remove(probe)
for size, label in sizes:
    cycles = int(size / bytes_per_row)
    trace = os.path.join(work, "trace.csv")
    rc_i, rss_i, t_i = measured([og, "interpolate", scene, waypoints, "-o", trace, "--cycles", str(cycles)])
    if rc_i != 0:
        sys.exit(f"bench_memory: interpolate failed ({rc_i})")
    actual = os.path.getsize(trace)
    rc_r, rss_r, t_r = measured([og, "run", scene, trace, "-q"])
    if rc_r not in (0, 1):
        sys.exit(f"bench_memory: run failed ({rc_r})")
    os.remove(trace)
    rows.append((label, actual, cycles, rss_r, t_r, rss_i, t_i))
    print(f"bench_memory: {label}: run {rss_r:.1f} MiB in {t_r:.1f} s, interpolate {rss_i:.1f} MiB", file=sys.stderr)

print("\n## Memory against trace length\n")
print("`scripts/bench_memory.py` (run by `scripts/bench.sh`): the paper's task 3 padded to each length with")
print("`octoguard interpolate --cycles`, then replayed with `octoguard run -q`; the peak resident set size")
print("of each process (GNU `time`, `%M`). Both stream the trace row by row, so memory is flat in trace")
print("length.\n")
print("| trace | bytes | cycles | `run` peak RSS | `run` time | `interpolate` peak RSS | `interpolate` time |")
print("|---|---|---|---|---|---|---|")
for label, actual, cycles, rss_r, t_r, rss_i, t_i in rows:
    print(f"| {label} | {actual:,} | {cycles:,} | {rss_r:.1f} MiB | {t_r:.1f} s | {rss_i:.1f} MiB | {t_i:.1f} s |".replace(",", " "))
spread = max(r[3] for r in rows) - min(r[3] for r in rows)
print(f"\nSpread of `run`'s peak RSS over the lengths: {spread:.1f} MiB "
      f"({'flat' if spread < 2.0 else 'NOT flat'}).\n")
