#!/usr/bin/env python3
"""campaign:two-shards-merge-equal-one-run and its negative control.

Two shards of a property campaign (scripts/campaign.py --shard 0/2 and 1/2,
--rounds 2) merged with --merge must give the same seeds, cases, classes and
failures as one run with --rounds 2 over the same seeds; merging a shard with
itself (overlapping seeds) must be refused.
    campaign_shard_test.py BUILD_DIR WORK_DIR [negative]
"""
import json, os, subprocess, sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
CAMPAIGN = os.path.join(ROOT, "scripts", "campaign.py")


def run(work, name, *extra):
    out = os.path.join(work, name + ".json")
    cmd = [sys.executable, CAMPAIGN, "--no-build", "--build-dir", BUILD, "--seed", "4100", "--batch", "15",
           "--rounds", "2", "--minutes", "30", "--json", out, "--out-dir", os.path.join(work, name), *extra]
    p = subprocess.run(cmd, capture_output=True, text=True)
    print(p.stdout[-600:])
    if p.returncode != 0:
        sys.exit("campaign %s failed (exit %d): %s" % (name, p.returncode, p.stderr[-400:]))
    with open(out) as f:
        return out, json.load(f)


def main():
    global BUILD
    BUILD, work = sys.argv[1], sys.argv[2]
    negative = len(sys.argv) > 3 and sys.argv[3] == "negative"
    os.makedirs(work, exist_ok=True)
    a_path, a = run(work, "shard0", "--shard", "0/2")
    if negative:
        merged = os.path.join(work, "self-merged.json")
        p = subprocess.run([sys.executable, CAMPAIGN, "--merge", a_path, a_path, "--json", merged], capture_output=True, text=True)
        print(p.stdout, p.stderr)
        if p.returncode == 2 and "disjoint" in p.stderr and not os.path.exists(merged):
            print("negative control: a merge of overlapping seeds is refused")
            return 0
        sys.exit("negative control failed: a shard merged with itself was accepted (exit %d)" % p.returncode)
    b_path, b = run(work, "shard1", "--shard", "1/2")
    _, one = run(work, "one")
    merged = os.path.join(work, "merged.json")
    p = subprocess.run([sys.executable, CAMPAIGN, "--merge", a_path, b_path, "--json", merged], capture_output=True, text=True)
    print(p.stdout, p.stderr)
    if p.returncode != 0:
        sys.exit("merge failed (exit %d)" % p.returncode)
    with open(merged) as f:
        m = json.load(f)
    assert a["seeds"] == [4100] and b["seeds"] == [4101], (a["seeds"], b["seeds"])
    assert m["seeds"] == one["seeds"] == [4100, 4101], (m["seeds"], one["seeds"])
    assert m["rounds"] == one["rounds"] == 2
    assert sorted(m["properties"]) == sorted(one["properties"]) and m["properties"], sorted(m["properties"])
    # Both engines, each property under its own: Hypothesis's where the build has the module.
    engines = {pr.get("engine") for pr in one["properties"].values()}
    assert "rapidcheck" in engines, engines
    if os.path.isdir(os.path.join(BUILD, "python", "octoguard")):
        hyp = sorted(k for k, pr in one["properties"].items() if pr.get("engine") == "hypothesis")
        assert hyp == ["hypothesis:P1", "hypothesis:P5", "hypothesis:X1"], hyp
        assert all(m["properties"][k]["engine"] == "hypothesis" for k in hyp)
    for name, pr in one["properties"].items():
        mp = m["properties"][name]
        assert pr["cases"] > 0, name
        assert mp["cases"] == pr["cases"], (name, mp["cases"], pr["cases"])
        assert mp["classes"] == pr["classes"], (name, mp["classes"], pr["classes"])
        assert mp["failures"] == pr["failures"], name
    total = sum(pr["cases"] for pr in one["properties"].values())
    print("two shards merged equal one run: %d properties, %d cases, seeds %s" % (len(one["properties"]), total, one["seeds"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
