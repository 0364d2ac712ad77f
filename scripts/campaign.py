#!/usr/bin/env python3
"""Property campaign with a time budget.

    scripts/campaign.py --minutes 10 --seed 1 [--batch 300] [--json FILE] [--out-dir DIR]

Runs every property (not the negative controls) of the property executables
again and again, each round with a new rapidcheck seed (seed, seed+1, ...)
and --batch cases per property, until the budget is spent. Prints progress,
then per property: cases run, the classes covered (rapidcheck's RC_CLASSIFY
and RC_TAG, weighted by cases), and failures. A failure keeps its rapidcheck
output in build/campaign/failures/ and, for P3, P4 and P6, its case file in
build/campaign/cases/ (replay it with `octoguard reproduce`). Exit code 1 if
anything failed. --json FILE writes the same results as JSON (the evidence
bundle's property campaign, scripts/evidence.py); --out-dir moves
build/campaign elsewhere.
"""
import argparse, collections, json, os, re, subprocess, sys, time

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
    a = ap.parse_args()
    EXES = [os.path.join(a.build_dir, "properties", "octoguard_properties"),
            os.path.join(a.build_dir, "properties", "octoguard_oracle_properties")]
    if not a.no_build:
        subprocess.run(["bash", os.path.join(ROOT, "scripts", "setup.sh")], check=True)
        subprocess.run(["cmake", "--preset", "release"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", "--preset", "release", "--target", "octoguard_properties",
                        "octoguard_oracle_properties"], cwd=ROOT, check=True)
    out_dir = os.path.abspath(a.out_dir) if a.out_dir else os.path.join(ROOT, "build", "campaign")
    os.makedirs(os.path.join(out_dir, "failures"), exist_ok=True)
    env = dict(os.environ, OCTOGUARD_CASE_DIR=os.path.join(out_dir, "cases"))
    cases = collections.Counter()
    titles = collections.defaultdict(set)
    classes = collections.defaultdict(collections.Counter)
    failures = []
    deadline = time.time() + 60 * a.minutes
    start = time.time()
    rnd = 0
    progress = []
    while time.time() < deadline:
        seed = a.seed + rnd
        for exe in EXES:
            env["RC_PARAMS"] = "seed=%d max_success=%d" % (seed, a.batch)
            p = subprocess.run([exe, "~[negative]"], env=env, capture_output=True, text=True)
            prop = None
            for line in p.stdout.splitlines():
                m = re.match(r"^- (.+)$", line)
                if m:
                    prop = m.group(1).split(":")[0]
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
            if p.returncode != 0:
                path = os.path.join(out_dir, "failures", "seed-%d-%s.log" % (seed, os.path.basename(exe)))
                with open(path, "w") as f:
                    f.write(p.stdout + p.stderr)
                if not any(s == seed for _, s in failures):
                    failures.append(("(see %s)" % path, seed))
        rnd += 1
        progress.append([round((time.time() - start) / 60, 3), sum(cases.values())])
        print("campaign: round %d (seed %d) done, %.1f min, %d cases so far, %d failures"
              % (rnd, seed, (time.time() - start) / 60, sum(cases.values()), len(failures)), flush=True)
    print("\ncampaign: %d rounds, seeds %d..%d, %.1f minutes, batch %d" % (rnd, a.seed, a.seed + rnd - 1,
                                                                      (time.time() - start) / 60, a.batch))
    for prop in sorted(cases):
        top = ", ".join("%s %d" % (k, v) for k, v in classes[prop].most_common(8))
        print("  %-4s %8d cases   classes: %s" % (prop, cases[prop], top or "-"))
    print("  failures: %d%s" % (len(failures), "".join("\n    %s with seed %d" % f for f in failures)))
    if a.json:
        before = set(os.listdir(os.path.join(out_dir, "cases"))) if os.path.isdir(os.path.join(out_dir, "cases")) else set()
        props = {}
        for prop in sorted(set(cases) | {p for p, _ in failures}):
            props[prop] = {"title": "; ".join(sorted(titles[prop])) or prop, "cases": cases[prop],
                           "classes": dict(classes[prop]),
                           "failures": [{"seed": s, "log": "see campaign failures"} for p, s in failures if p == prop]}
        res = {"complete": True, "seeds": list(range(a.seed, a.seed + rnd)), "minutes": round((time.time() - start) / 60, 3),
               "batch": a.batch, "rounds": rnd, "properties": props, "progress": progress,
               "unattributed_failures": [{"what": p, "seed": s} for p, s in failures if p not in props],
               "case_files": sorted(before)}
        with open(a.json + ".tmp", "w") as f:
            json.dump(res, f, indent=1)
        os.replace(a.json + ".tmp", a.json)
    return 1 if failures else 0

if __name__ == "__main__":
    sys.exit(main())
