#!/usr/bin/env python3
"""Property campaign with a time budget.

    scripts/campaign.py --minutes 10 --seed 1 [--batch 300] [--json FILE] [--out-dir DIR]
                        [--rounds R] [--shard I/N]
    scripts/campaign.py --merge A.json B.json ... --json OUT.json

Runs every property (not the negative controls) of the property executables
again and again, each round with a new rapidcheck seed (seed, seed+1, ...) and
--batch cases per property, until the budget is spent. Each property runs in a
process of its own, one per core at a time (rapidcheck seeds a property from
the seed and its name, so it draws the same cases alone). Prints progress,
then per property: cases run, the classes covered (rapidcheck's RC_CLASSIFY
and RC_TAG, weighted by cases), and failures. A failure keeps its rapidcheck
output in build/campaign/failures/ and, for P3, P4 and P6, its case file in
build/campaign/cases/ (replay it with `octoguard reproduce`). Exit code 1 if
anything failed. --json FILE writes the same results as JSON (the evidence
bundle's property campaign, scripts/evidence.py); --out-dir moves
build/campaign elsewhere.

Hypothesis (the Python properties of tests/python/test_properties.py, where
the build has the Python module): each round also runs them, every property
but the negative controls, with --hypothesis-seed = the round's seed and
--batch examples per property, their example database in
OUT_DIR/hypothesis-db. Their counts (passing examples) and classes (the
properties' hypothesis.event calls) are recorded under the names
"hypothesis:P1", "hypothesis:X1" and "hypothesis:P5", with "engine":
"hypothesis" (the rapidcheck properties have "engine": "rapidcheck"); a
failing X1 example is written as a case file in OUT_DIR/cases.
--no-hypothesis leaves them out.

Sharding (campaigns past one machine): round r uses seed + r; --shard I/N
runs only the rounds r with r mod N = I, so N shards (machines, or jobs of a
CI matrix) draw disjoint seeds. --rounds R stops after the rounds r < R (with
--shard, those of the shard), so R rounds split over N shards cover exactly
the seeds of one run with --rounds R. --merge adds the JSON results of shards
(cases and classes add, seeds are unioned and must be disjoint, failures are
kept) into one result of the same form.
"""
import argparse, collections, concurrent.futures, json, os, re, subprocess, sys, time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--batch", type=int, default=300, help="cases per property per round")
    ap.add_argument("--no-build", action="store_true")
    ap.add_argument("--json", help="write the results as JSON to this file")
    ap.add_argument("--out-dir", help="failures and case files go here (default build/campaign)")
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build", "release"),
                    help="where the property executables are (copy them elsewhere to keep building meanwhile)")
    ap.add_argument("--rounds", type=int, help="stop after the rounds r < ROUNDS (of this shard)")
    ap.add_argument("--shard", help="I/N: run the rounds r with r mod N = I")
    ap.add_argument("--merge", nargs="+", metavar="JSON", help="merge shard results into --json")
    ap.add_argument("--no-hypothesis", action="store_true", help="leave out the Hypothesis properties")
    a = ap.parse_args()
    if a.merge:
        if not a.json:
            ap.error("--merge needs --json OUT")
        return merge(a.merge, a.json)
    shard, shards = 0, 1
    if a.shard:
        m = re.match(r"^(\d+)/(\d+)$", a.shard)
        if not m or not 0 <= int(m.group(1)) < int(m.group(2)):
            ap.error("--shard must be I/N with 0 <= I < N, got %r" % a.shard)
        shard, shards = int(m.group(1)), int(m.group(2))
    EXES = [os.path.join(a.build_dir, "properties", "octoguard_properties"),
            os.path.join(a.build_dir, "properties", "octoguard_oracle_properties")]
    if not a.no_build:
        subprocess.run(["bash", os.path.join(ROOT, "scripts", "setup.sh")], check=True)
        subprocess.run(["cmake", "--preset", "release"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", "--preset", "release", "--target", "octoguard_properties",
                        "octoguard_oracle_properties"]
                       + ([] if a.no_hypothesis else ["octoguard_python"]), cwd=ROOT, check=True)
    out_dir = os.path.abspath(a.out_dir) if a.out_dir else os.path.join(ROOT, "build", "campaign")
    os.makedirs(os.path.join(out_dir, "failures"), exist_ok=True)
    env = dict(os.environ, OCTOGUARD_CASE_DIR=os.path.join(out_dir, "cases"))
    # The campaign's units: every property test case of every executable.
    UNITS = []
    for exe in EXES:
        p = subprocess.run([exe, "--list-test-names-only", "~[negative]"], capture_output=True, text=True)
        names = [n.strip() for n in p.stdout.splitlines() if n.strip()]
        if p.returncode < 0 or not names:
            sys.exit("campaign: %s lists no property (exit %d): %s" % (exe, p.returncode, p.stderr[-400:]))
        UNITS += [(exe, n) for n in names]
    # The Hypothesis properties: one unit, where the module is built.
    pymod = os.path.join(a.build_dir, "python", "octoguard")
    hypothesis = not a.no_hypothesis and os.path.isdir(pymod) and any(
        f.startswith("_octoguard") for f in os.listdir(pymod))
    if hypothesis:
        UNITS.append((HYPOTHESIS, "tests/python/test_properties.py"))
    elif not a.no_hypothesis:
        print("campaign: no Python module in %s: the Hypothesis properties are left out" % pymod, flush=True)
    engines = {}
    last_seconds = {}
    cases = collections.Counter()
    titles = collections.defaultdict(set)
    classes = collections.defaultdict(collections.Counter)
    failures = []
    deadline = time.time() + 60 * a.minutes
    start = time.time()
    rnd = 0           # rounds run by this shard
    r = shard         # the campaign's round number: seed + r
    seeds = []
    progress = []
    while time.time() < deadline and (a.rounds is None or r < a.rounds):
        seed = a.seed + r
        seeds.append(seed)
        # Each property (a Catch test case) runs in a process of its own,
        # as many side by side as there are cores, the longest of the last
        # round first. rapidcheck seeds each property from the seed and the
        # property's name, so a property draws the same cases alone as among
        # the others; the outputs are read in the listing's order, so the
        # result does not depend on which process finishes first.
        env["RC_PARAMS"] = "seed=%d max_success=%d" % (seed, a.batch)
        order = sorted(range(len(UNITS)), key=lambda k: -last_seconds.get(k, 0.0))

        def run_unit(k):
            exe, name = UNITS[k]
            t = time.time()
            if exe == HYPOTHESIS:
                henv = dict(env, PYTHONPATH=os.path.join(a.build_dir, "python"), HYPOTHESIS_EXAMPLES=str(a.batch),
                            OCTOGUARD_HYPOTHESIS_DB=os.path.join(out_dir, "hypothesis-db"))
                p = subprocess.run([PYTHON, "-m", "pytest", "-q", "-p", "no:cacheprovider", os.path.join(ROOT, name),
                                    "-k", "not negative", "--hypothesis-seed=%d" % seed, "--hypothesis-show-statistics"],
                                   env=henv, capture_output=True, text=True, cwd=ROOT)
                last_seconds[k] = time.time() - t
                return k, p
            p = subprocess.run([exe, catch_spec(name)], env=env, capture_output=True, text=True)
            last_seconds[k] = time.time() - t
            return k, p

        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, os.cpu_count() or 1)) as pool:
            done = dict(pool.map(run_unit, order))
        for k, (exe, name) in enumerate(UNITS):
            p = done[k]
            if exe == HYPOTHESIS:
                stats = parse_hypothesis(p.stdout)
                for prop, st in stats.items():
                    engines[prop] = "hypothesis"
                    titles[prop].add(st["title"])
                    cases[prop] += st["passing"]
                    for c, n in st["classes"].items():
                        classes[prop][c] += n
                    if st["failing"]:
                        failures.append((prop, seed))
                if p.returncode != 0 or len(stats) != len(HYPOTHESIS_PROPERTIES):
                    path = os.path.join(out_dir, "failures", "seed-%d-hypothesis.log" % seed)
                    with open(path, "w") as f:
                        f.write("%s\n%s%s" % (name, p.stdout, p.stderr))
                    if not any(s == seed and pr.startswith("hypothesis:") for pr, s in failures):
                        failures.append(("(see %s)" % path, seed))
                continue
            prop = None
            for line in p.stdout.splitlines():
                m = re.match(r"^- (.+)$", line)
                if m:
                    prop = m.group(1).split(":")[0]
                    engines[prop] = "rapidcheck"
                    titles[prop].add(m.group(1))
                    continue
                m = re.match(r"^OK, passed (\d+) tests", line)
                if m and prop:
                    n = int(m.group(1))
                    cases[prop] += n
                    current = n
                    continue
                m = re.match(r"^\s*([\d.]+)% - (.+)$", line)
                if m and prop:
                    classes[prop][m.group(2)] += round(float(m.group(1)) * current / 100)
                    continue
                if line.startswith("Falsifiable") and prop:
                    failures.append((prop, seed))
                    cases[prop] += 0
            ran_one = re.search(r"\bin 1 test case\b|test cases: +1 \|", p.stdout)
            if p.returncode != 0 or not ran_one:
                path = os.path.join(out_dir, "failures", "seed-%d-%s-%d.log" % (seed, os.path.basename(exe), k))
                with open(path, "w") as f:
                    f.write("%s %s\n%s%s" % (exe, name, p.stdout, p.stderr))
                if not any(s == seed for _, s in failures):
                    failures.append(("(see %s)" % path, seed))
        rnd += 1
        r += shards
        elapsed = time.time() - start
        progress.append([round(elapsed / 60, 3), sum(cases.values())])
        if a.rounds is not None:
            left_rounds = len(range(r, a.rounds, shards))
            remaining = min(deadline - time.time(), elapsed / rnd * left_rounds)
        else:
            remaining = deadline - time.time()
        print("campaign: round %d (seed %d) done, %d cases so far (%.0f cases/s), %d failures, %.1f min elapsed, "
              "at most %.1f min left" % (rnd, seed, sum(cases.values()), sum(cases.values()) / max(elapsed, 1e-9),
                                         len(failures), elapsed / 60, max(0.0, remaining) / 60), flush=True)
    print("\ncampaign: %d rounds%s, seeds %s, %.1f minutes, batch %d" % (
        rnd, " (shard %d of %d)" % (shard, shards) if shards > 1 else "", seed_text(seeds), (time.time() - start) / 60,
        a.batch))
    for prop in sorted(cases):
        top = ", ".join("%s %d" % (k, v) for k, v in classes[prop].most_common(8))
        print("  %-4s %8d cases   classes: %s" % (prop, cases[prop], top or "-"))
    print("  failures: %d%s" % (len(failures), "".join("\n    %s with seed %d" % f for f in failures)))
    if a.json:
        before = set(os.listdir(os.path.join(out_dir, "cases"))) if os.path.isdir(os.path.join(out_dir, "cases")) else set()
        props = {}
        for prop in sorted(set(cases) | {p for p, _ in failures}):
            props[prop] = {"title": "; ".join(sorted(titles[prop])) or prop, "engine": engines.get(prop, "rapidcheck"),
                           "cases": cases[prop],
                           "classes": dict(classes[prop]),
                           "failures": [{"seed": s, "log": "see campaign failures"} for p, s in failures if p == prop]}
        res = {"complete": True, "seeds": seeds, "minutes": round((time.time() - start) / 60, 3),
               "batch": a.batch, "rounds": rnd, "properties": props, "progress": progress,
               "unattributed_failures": [{"what": p, "seed": s} for p, s in failures if p not in props],
               "case_files": sorted(before)}
        with open(a.json + ".tmp", "w") as f:
            json.dump(res, f, indent=1)
        os.replace(a.json + ".tmp", a.json)
    return 1 if failures else 0


HYPOTHESIS = "hypothesis"
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable  # Debian's, with its packages
# Test function -> the campaign's name and title of each Hypothesis property.
HYPOTHESIS_PROPERTIES = {
    "test_conservative_predicate": ("hypothesis:P1", "P1 (Hypothesis): the conservative predicate against the exact oracle"),
    "test_octree_equals_naive": ("hypothesis:X1", "X1 (Hypothesis): the octree equals the naive index under random steps"),
    "test_buffer_complete_within_the_speed_bound": (
        "hypothesis:P5", "P5 (Hypothesis): the derived buffer warns in time for motion within the speed bound"),
}


def parse_hypothesis(text):
    """pytest --hypothesis-show-statistics output -> {name: {title, passing,
    failing, classes}}: passing examples summed over the phases, each
    event's share of the examples as a count."""
    out, cur = {}, None
    for line in text.splitlines():
        m = re.match(r"^\S*::(test_\w+):\s*$", line)
        if m:
            cur = None
            if m.group(1) in HYPOTHESIS_PROPERTIES:
                name, title = HYPOTHESIS_PROPERTIES[m.group(1)]
                cur = out.setdefault(name, {"title": title, "passing": 0, "failing": 0, "invalid": 0, "classes": {},
                                            "_events": []})
            continue
        if cur is None:
            continue
        m = re.match(r"^\s*- (\d+) passing examples?, (\d+) failing examples?, (\d+) invalid examples?", line)
        if m:
            cur["passing"] += int(m.group(1))
            cur["failing"] += int(m.group(2))
            cur["invalid"] += int(m.group(3))
            continue
        m = re.match(r"^\s*\* ([\d.]+)%, (.+)$", line)
        if m:
            cur["_events"].append((float(m.group(1)), m.group(2).strip()))
    for st in out.values():
        total = st["passing"] + st["failing"] + st["invalid"]
        for pct, ev in st.pop("_events"):
            st["classes"][ev] = st["classes"].get(ev, 0) + round(pct * total / 100)
    return out


def catch_spec(name):
    """A Catch test spec that matches the test case `name` alone: the
    characters Catch reads as syntax are escaped."""
    return "".join("\\" + c if c in ',[]~*\\"' else c for c in name)


def seed_text(seeds):
    if not seeds:
        return "none"
    if seeds == list(range(seeds[0], seeds[-1] + 1)):
        return "%d..%d" % (seeds[0], seeds[-1])
    return ", ".join(str(x) for x in seeds) if len(seeds) <= 8 else "%d seeds from %d to %d" % (len(seeds), seeds[0], seeds[-1])


def merge(paths, out):
    """Adds the results of campaign shards (their JSON files) into one."""
    results = []
    for p in paths:
        with open(p, encoding="utf-8") as f:
            results.append(json.load(f))
    seen = {}
    for p, res in zip(paths, results):
        for s in res["seeds"]:
            if s in seen:
                print("campaign: seed %d is in both %s and %s: shards must draw disjoint seeds" % (s, seen[s], p),
                      file=sys.stderr)
                return 2
            seen[s] = p
    if len({r["batch"] for r in results}) != 1:
        print("campaign: the shards ran different batches (%s)" % sorted({r["batch"] for r in results}), file=sys.stderr)
        return 2
    props = {}
    for res in results:
        for name, pr in res["properties"].items():
            m = props.setdefault(name, {"title": pr["title"], "engine": pr.get("engine", "rapidcheck"), "cases": 0,
                                        "classes": collections.Counter(), "failures": []})
            m["cases"] += pr["cases"]
            m["classes"].update(pr["classes"])
            m["failures"] += pr["failures"]
            if pr["title"] not in m["title"].split("; "):
                m["title"] = "; ".join(sorted(set(m["title"].split("; ")) | set(pr["title"].split("; "))))
    for m in props.values():
        m["classes"] = dict(m["classes"])
    merged = {"complete": all(r.get("complete", False) for r in results), "seeds": sorted(seen),
              "minutes": round(max(r["minutes"] for r in results), 3), "batch": results[0]["batch"],
              "rounds": sum(r["rounds"] for r in results), "properties": {k: props[k] for k in sorted(props)},
              "progress": [pt for r in results for pt in r.get("progress", [])],
              "unattributed_failures": [u for r in results for u in r.get("unattributed_failures", [])],
              "case_files": sorted({c for r in results for c in r.get("case_files", [])}), "shards": len(results)}
    with open(out + ".tmp", "w") as f:
        json.dump(merged, f, indent=1)
    os.replace(out + ".tmp", out)
    total = sum(m["cases"] for m in props.values())
    nf = sum(len(m["failures"]) for m in props.values()) + len(merged["unattributed_failures"])
    print("campaign: merged %d shards: %d rounds, seeds %s, %d cases, %d failures -> %s"
          % (len(results), merged["rounds"], seed_text(merged["seeds"]), total, nf, out))
    return 1 if nf else 0


if __name__ == "__main__":
    sys.exit(main())
