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


def cli_run(folder, name):
    """The command line's imminent pairs and its summary (report hash)."""
    out = subprocess.run([CLI, "run", os.path.join(ROOT, "scenarios", folder, "scene.json"),
                          os.path.join(ROOT, "scenarios", folder, name), "--format", "jsonl", "--clock", "none"],
                         capture_output=True, text=True)
    pairs, summary = [], None
    for line in out.stdout.splitlines():
        e = json.loads(line)
        if e.get("summary"):
            summary = e
        elif e.get("kind") == "imminent-collision":
            pairs.append((e["cycle"], e["a"], e["b"], e["gap_m"], e["required_separation_m"]))
    assert summary is not None, out.stderr
    return pairs, summary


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
    theirs, summary = cli_run(folder, name)
    assert mine == theirs  # the same pairs, cycles and distances, to the bit (JSON round-trips doubles)
    assert int(r["pair_count"].sum()) == len(theirs)
    # The same report hash: every event, imminent or not, byte for byte.
    assert m.report_hash == summary["report_hash"]
    assert len(m.report_hash) == 16


def test_report_hash_of_steps_equals_run_and_differs_on_another_trace():
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
    _, data = trace("paper", "task2.csv")
    m = octoguard.Monitor(scene)
    for row in data:
        m.step(row[1:], t=row[0])
    whole = octoguard.Monitor(scene)
    whole.run(data[:, 1:], times=data[:, 0])
    assert m.report_hash == whole.report_hash
    assert m.report_hash == m.report_hash  # asking twice changes nothing
    # Negative control: one cycle fewer is another report, another hash.
    short = octoguard.Monitor(scene)
    short.run(data[:-1, 1:], times=data[:-1, 0])
    assert m.report_hash != short.report_hash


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


def test_no_view_outlives_its_owner():
    """Run under ASan in CI (.ci/run): a use after free here is fatal there."""
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
    _, data = trace("paper", "task3.csv")
    m = octoguard.Monitor(scene)
    del scene  # the monitor keeps its own copy of the scene
    gc.collect()
    Q = data[:, 1:]  # a strided view: converted to a C-contiguous copy, not read in place
    assert not Q.flags["C_CONTIGUOUS"]
    before = Q.copy()
    r = m.run(Q)
    assert np.array_equal(Q, before)  # the input is never written
    contiguous = octoguard.Monitor(octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json")))
    contiguous.run(np.ascontiguousarray(Q))
    assert contiguous.report_hash == m.report_hash
    svg = m.render()
    assert "paper" in svg
    p = octoguard.sphere(np.array([1.0, 2.0, 3.0]), 0.5)
    a = p.a
    del p
    gc.collect()
    assert a.tolist() == [1.0, 2.0, 3.0] and a.flags["OWNDATA"]  # a copy, not a view into the freed primitive
    names = r["primitive_names"]
    del m, r
    gc.collect()
    assert len(names) == 35 and all(isinstance(n, str) for n in names)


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
    ix = octoguard.Index([-1, -1, -1], 2.0, 0.125)
    ix.add(octoguard.sphere([0, 0, 0], 0.1), True)
    ix.step({0: octoguard.sphere([0.01, 0, 0], 0.1)})
    assert repr(ix) == "<octoguard.Index 1 primitives, 1 steps>"
    assert scene.buffer_m == pytest.approx(1.2 * 0.0254) and m.buffer_m == scene.buffer_m


PANDA = os.path.join(ROOT, "scenarios", "robots", "franka_panda", "moveit_resources")


def panda_urdf(**kw):
    return octoguard.load_urdf(os.path.join(PANDA, "panda_description", "urdf", "panda.urdf"),
                               packages={"moveit_resources_panda_description": os.path.join(PANDA, "panda_description")},
                               srdf=os.path.join(PANDA, "panda_moveit_config", "config", "panda.srdf"), **kw)


def test_load_urdf_equals_the_imported_scene_file(tmp_path):
    scene = panda_urdf()
    out = tmp_path / "panda.json"
    subprocess.run([CLI, "import", os.path.join(PANDA, "panda_description", "urdf", "panda.urdf"),
                    "--srdf", os.path.join(PANDA, "panda_moveit_config", "config", "panda.srdf"),
                    "--package", "moveit_resources_panda_description=" + os.path.join(PANDA, "panda_description"),
                    "-o", str(out)], check=True, capture_output=True)
    written = octoguard.load_scene(str(out))
    assert scene.robots == written.robots == ["panda"]
    assert [j["name"] for j in scene.joints] == scene.joint_names == written.joint_names
    assert scene.joints[0]["type"] == "revolute" and scene.joints[0]["velocity"] == pytest.approx(2.3925)
    assert [p["name"] for p in scene.primitives] == [p["name"] for p in written.primitives]
    assert scene.buffer_m == pytest.approx(written.buffer_m, rel=1e-12)
    assert scene.mesh_fits and all(f["slack_m"] >= 0 and len(f["parts"]) == 1 and f["met"] == (f["slack_m"] <= 0.01)
                                   and f["parts"][0]["shape"] in ("box", "capsule", "sphere") for f in scene.mesh_fits)
    assert sorted(f["parts"][0]["primitive"] for f in scene.mesh_fits) == sorted(p["name"] for p in scene.primitives)
    # A cover of up to 16 primitives per link: more primitives, less slack.
    covered = octoguard.load_urdf(os.path.join(PANDA, "panda_description", "urdf", "panda.urdf"),
                                  packages={"moveit_resources_panda_description": os.path.join(PANDA, "panda_description")},
                                  fit_max_primitives=16)
    assert len(covered.primitives) > len(scene.primitives)
    assert all(1 <= len(c["parts"]) <= 16 and c["slack_m"] <= f["slack_m"] + 1e-6 for c, f in zip(covered.mesh_fits, scene.mesh_fits))
    assert any("mimics" in n for n in scene.notes)
    # The same reports over a sweep of every joint.
    rng = np.random.default_rng(3)
    lo = np.array([j["lower"] for j in scene.joints])
    hi = np.array([j["upper"] for j in scene.joints])
    Q = lo + (hi - lo) * np.linspace(0, 1, 200)[:, None] * rng.uniform(0.3, 1.0, len(lo))
    ma, mb = octoguard.Monitor(scene), octoguard.Monitor(written)
    a, b = ma.run(Q), mb.run(Q)
    assert ma.report_hash == mb.report_hash and np.array_equal(a["pair_count"], b["pair_count"])


def test_load_urdf_errors_are_located(tmp_path):
    with pytest.raises(octoguard.Error, match="no-such.urdf"):
        octoguard.load_urdf(str(tmp_path / "no-such.urdf"))
    with pytest.raises(octoguard.Error, match="package"):
        octoguard.load_urdf(os.path.join(PANDA, "panda_description", "urdf", "panda.urdf"))  # its package unknown
    with pytest.raises(octoguard.Error, match="cycle_s"):
        panda_urdf(cycle_s=0.0)


def test_render_draws_the_last_cycle(tmp_path):
    scene = octoguard.load_scene(os.path.join(ROOT, "scenarios", "paper", "scene.json"))
    _, data = trace("paper", "task3.csv")
    m = octoguard.Monitor(scene)
    before = m.render()
    assert "before the first cycle" in before and "highlight" not in before.split("</style>")[-1]
    # Run up to the cycle with the most imminent pairs, and draw it.
    k = int(np.argmax(octoguard.Monitor(scene).run(data[:, 1:], times=data[:, 0])["pair_count"]))
    r = m.run(data[:k + 1, 1:], times=data[:k + 1, 0])
    last = int(r["pair_count"][-1])
    assert last >= 1
    path = tmp_path / "last.svg"
    svg = m.render(octree=True, path=str(path))
    assert path.read_text() == svg and svg.lstrip().startswith(("<?xml", "<svg"))
    assert "cycle %d" % k in svg
    for view in ("view-top", "view-front", "view-side", "view-oblique"):
        assert 'id="%s"' % view in svg
    assert svg.count('class="pair"') == 4 * last  # every imminent pair of the last cycle, in each view
    assert 'class="cell"' in svg
    a, b = m.primitive_names[0], m.primitive_names[-1]
    one = m.render(pair=(a, b))
    assert one.count('class="pair"') == 4 and 'data-name="%s"' % a in one
    with pytest.raises(octoguard.Error, match="pair names no primitive"):
        m.render(pair=(a, "no/such"))


def test_poses_move_a_movable_object(tmp_path):
    with open(os.path.join(ROOT, "scenarios", "paper", "scene.json")) as f:
        s = json.load(f)
    s["objects"].append({"name": "tote", "pose": {"xyz_m": [2.5, 2.5, 1.5]},
                         "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.05}, "movable": True})
    p = tmp_path / "tote.json"
    p.write_text(json.dumps(s))
    scene = octoguard.load_scene(str(p))
    assert {"name": "tote", "kind": "sphere", "owner": None, "moving": True} in scene.primitives
    m = octoguard.Monitor(scene)
    q = np.zeros(14)
    assert not any("tote" in (a, b) for a, b, _, _ in m.step(q)["pairs"])
    # Moved onto the floor's top face (z = -0.95 m) by a pose: it must warn against the floor.
    X = np.eye(4)
    X[:3, 3] = [2.5, 2.5, -0.95]
    near = m.step(q, poses={"tote": X})
    assert near["cycle"] == 1
    assert [(a, b) for a, b, g, _ in near["pairs"] if "tote" in (a, b)] == [("floor", "tote")] or \
        [(a, b) for a, b, g, _ in near["pairs"] if "tote" in (a, b)] == [("tote", "floor")]
    assert all(g < 0 for a, b, g, _ in near["pairs"] if "tote" in (a, b))
    with pytest.raises(octoguard.Error, match=r"no movable object of that name \(movable: tote\)"):
        m.step(q, poses={"crate": X})
    with pytest.raises(octoguard.Error, match="4 x 4"):
        m.step(q, poses={"tote": np.eye(3)})
