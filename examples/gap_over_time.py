#!/usr/bin/python3
"""The closest imminent pair's gap over time against the safety buffer, for
the paper's task 3, drawn with matplotlib (docs/python.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/gap_over_time.py OUT.svg

The SVG is deterministic (no date, a fixed hash salt), so ctest regenerates it
and compares it with docs/pictures/task3-gap.svg."""
import os
import sys

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import octoguard  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "docs", "pictures", "task3-gap.svg")

scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
data = np.loadtxt(os.path.join(ROOT, "scenarios", "paper", "task3.csv"), delimiter=",", skiprows=1)
monitor = octoguard.Monitor(scene)
result = monitor.run(data[:, 1:], times=data[:, 0])
t = data[:, 0]
gap = result["min_gap_m"]
warned = result["pair_count"] > 0

plt.rcParams["svg.hashsalt"] = "octoguard"
fig, ax = plt.subplots(figsize=(7, 3.2))
ax.axhline(1000 * monitor.buffer_m, color="#c62828", linestyle="--", linewidth=1,
           label="required separation (the buffer, %.1f mm)" % (1000 * monitor.buffer_m))
ax.plot(t, np.where(warned, 1000 * gap, np.nan), "-", linewidth=1.5, color="#1565c0",
        label="closest imminent pair's gap (while one warns)")
ax.set_xlabel("time (s)")
ax.set_ylabel("gap (mm)")
ax.set_title("Paper task 3: %d of %d cycles warn" % (int(warned.sum()), len(t)))
ax.set_xlim(t[0], t[-1])
ax.set_ylim(0, 1000 * monitor.buffer_m * 1.25)
ax.legend(loc="lower left", fontsize=8)
fig.tight_layout()
fig.savefig(out, format="svg", metadata={"Date": None, "Creator": None})
print("gap_over_time: wrote %s (%d warning cycles, closest gap %.2f mm)" % (out, int(warned.sum()), 1000 * gap.min()))
