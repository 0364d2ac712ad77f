"""The Python module against the command line (ctest python:module).

Run with Debian's python3 and pytest, PYTHONPATH at the build tree's python
folder and OCTOGUARD naming the built command (tests/CMakeLists.txt does)."""
import gc
import json
import os
import subprocess

import numpy as np
import pytest

import octoguard

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("OCTOGUARD", os.path.join(ROOT, "build", "release", "src", "cli", "octoguard"))
SCENARIOS = [("paper", "task1.csv"), ("paper", "task2.csv"), ("paper", "task3.csv"), ("dual_iiwa", "approach.csv")]


def trace(folder, name):
    path = os.path.join(ROOT, "scenarios", folder, name)
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def cli_pairs(folder, name):
    out = subprocess.run([CLI, "run", os.path.join(ROOT, "scenarios", folder, "scene.json"),
                          os.path.join(ROOT, "scenarios", folder, name), "--format", "jsonl", "--clock", "none"],
                         capture_output=True, text=True)
    pairs = []
    for line in out.stdout.splitlines():
        e = json.loads(line)
        if e.get("kind") == "imminent-collision":
            pairs.append((e["cycle"], e["a"], e["b"], e["gap_m"], e["required_separation_m"]))
    return pairs


@pytest.mark.parametrize("folder,name", SCENARIOS)
def test_run_equals_the_command_line(folder, name):
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", folder, "scene.json"))
    header, data = trace(folder, name)
    m = octoguard.Monitor(scene)
    assert header[0] == "time_s" and header[1:] == m.joint_names
    r = m.run(data[:, 1:], times=data[:, 0])
    names = r["primitive_names"]
    mine = [(int(c), names[a], names[b], float(g), float(q))
            for c, (a, b), g, q in zip(r["pair_cycle"], r["pairs"], r["pair_gap_m"], r["pair_required_m"])]
    theirs = cli_pairs(folder, name)
    assert mine == theirs  # the same pairs, cycles and distances, to the bit (JSON round-trips doubles)
    assert int(r["pair_count"].sum()) == len(theirs)


def test_step_equals_run_cycle_by_cycle():
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
    _, data = trace("paper", "task3.csv")
    r = octoguard.Monitor(scene).run(data[:, 1:], times=data[:, 0])
    m = octoguard.Monitor(scene)
    for i, row in enumerate(data):
        rep = m.step(row[1:], t=row[0])
        assert rep["cycle"] == i
        assert len(rep["pairs"]) == r["pair_count"][i]
        assert len(rep["events"]) == r["event_count"][i]
        if rep["pairs"]:
            assert min(p[2] for p in rep["pairs"]) == r["min_gap_m"][i]
        else:
            assert np.isinf(r["min_gap_m"][i])


def test_shapes_dtypes_and_owned_memory():
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
    _, data = trace("paper", "task3.csv")
    m = octoguard.Monitor(scene)
    r = m.run(np.ascontiguousarray(data[:100, 1:]).astype(np.float32))  # other dtypes are converted
    for k in ("pair_count", "event_count", "pair_cycle", "pairs"):
        assert r[k].dtype == np.int64
    for k in ("min_gap_m", "pair_gap_m", "pair_required_m"):
        assert r[k].dtype == np.float64
    assert r["pair_count"].shape == (100,) and r["pairs"].shape == (len(r["pair_cycle"]), 2)
    # The results own their memory: they outlive the monitor and are writeable.
    del m
    gc.collect()
    r["min_gap_m"][0] = 1.0
    assert r["min_gap_m"][0] == 1.0 and r["min_gap_m"].flags["OWNDATA"]
    assert np.isfinite(r["min_gap_m"]).sum() + np.isinf(r["min_gap_m"]).sum() == 100


def test_errors_are_located():
    with pytest.raises(octoguard.Error, match="cannot open the file"):
        octoguard.load_scene("no-such-scene.json")
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
    m = octoguard.Monitor(scene)
    with pytest.raises(octoguard.Error, match=r"q must have shape \(14,\)"):
        m.step(np.zeros(3))
    with pytest.raises(octoguard.Error, match=r"Q must have shape \(cycles, 14\)"):
        m.run(np.zeros((5, 13)))
    with pytest.raises(octoguard.Error, match="expected octree, rebuild"):
        octoguard.Monitor(scene, index="kd-tree")
    assert isinstance(octoguard.Error("x"), ValueError)


def test_a_bad_scene_names_file_and_field(tmp_path):
    with open(os.path.join(ROOT, "scenarios", "paper", "scene.json")) as f:
        s = json.load(f)
    s["timing"]["cycle_s"] = -1
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(s))
    with pytest.raises(octoguard.Error) as e:
        octoguard.load_scene(str(bad))
    assert "bad.json" in str(e.value) and "cycle_s" in str(e.value)


def test_input_faults_are_events_and_repr():
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
    m = octoguard.Monitor(scene)
    q = np.zeros(14)
    q[3] = np.nan
    rep = m.step(q)
    assert any(e["kind"] == "input-fault" and e["joint"] == "left/j4" for e in rep["events"])
    assert repr(scene).startswith("<octoguard.Scene ") and "2 robot(s)" in repr(scene)
    assert repr(m) == "<octoguard.Monitor 14 joints, 35 primitives>"
    assert scene.buffer_m == pytest.approx(1.2 * 0.0254) and m.buffer_m == scene.buffer_m
