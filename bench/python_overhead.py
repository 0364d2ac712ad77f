#!/usr/bin/python3
"""Monitor.run over a 10 000-cycle array against the plain C++ loop of
Monitor::Step over the same rows, side by side in one process (two fresh
monitors, rounds alternating, each's fastest round). Prints the Markdown
section of docs/benchmarks.md. Needs PYTHONPATH at the build tree's python/.

    bench/python_overhead.py [--quick]"""
import os
import sys
import time

import numpy as np

import octoguard

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
quick = "--quick" in sys.argv
scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
task = np.loadtxt(os.path.join(ROOT, "scenarios", "paper", "task3.csv"), delimiter=",", skiprows=1)[:, 1:]
# 10 000 cycles of continuous motion: the task forwards, backwards, forwards ...
rows = np.concatenate([task if k % 2 == 0 else task[::-1] for k in range(5)])[:10000]
rows = np.ascontiguousarray(rows)
rounds = 3 if quick else 9
py_best, cpp_best = float("inf"), float("inf")
for _ in range(rounds):
    m = octoguard.Monitor(scene)
    t0 = time.perf_counter()
    r = m.run(rows)
    py_best = min(py_best, time.perf_counter() - t0)
    cpp_best = min(cpp_best, octoguard.Monitor(scene)._cpp_loop_seconds(rows))
n = len(rows)
ratio = py_best / cpp_best
print("\n## The Python module against the C++ loop\n")
print("`Monitor.run` over a %d-cycle array (the paper's task 3, forwards and backwards) against the plain C++ loop of "
      "`Monitor::Step` over the same rows, in the same process, each the fastest of %d alternating rounds on a fresh "
      "monitor (`bench/python_overhead.py`). `run` also collects every pair into numpy arrays. Target: at most 10 %% "
      "more per cycle.\n" % (n, rounds))
print("| loop | us per cycle | pairs reported |")
print("|---|---|---|")
print("| C++ (`Monitor::Step` per row) | %.3f | - |" % (1e6 * cpp_best / n))
print("| Python, `Monitor.run` | %.3f | %d |" % (1e6 * py_best / n, int(r["pair_count"].sum())))
print("\nPython / C++ = %.3f: %s (target <= 1.10)." % (ratio, "met" if ratio <= 1.10 else "missed"))
