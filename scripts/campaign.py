#!/usr/bin/env python3
"""Property campaign with a time budget.

    scripts/campaign.py --minutes 10 --seed 1 [--batch 300]

Runs every property (not the negative controls) of the property executables
again and again, each round with a new rapidcheck seed (seed, seed+1, ...)
and --batch cases per property, until the budget is spent. Prints progress,
then per property: cases run, the classes covered (rapidcheck's RC_CLASSIFY
and RC_TAG, weighted by cases), and failures. A failure keeps its rapidcheck
output in build/campaign/failures/ and, for P3, P4 and P6, its case file in
build/campaign/cases/ (replay it with `octoguard reproduce`). Exit code 1 if
anything failed.
"""
import argparse, collections, os, re, subprocess, sys, time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--batch", type=int, default=300, help="cases per property per round")
    ap.add_argument("--no-build", action="store_true")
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
    out_dir = os.path.join(ROOT, "build", "campaign")
    os.makedirs(os.path.join(out_dir, "failures"), exist_ok=True)
    env = dict(os.environ, OCTOGUARD_CASE_DIR=os.path.join(out_dir, "cases"))
    cases = collections.Counter()
    classes = collections.defaultdict(collections.Counter)
    failures = []
    deadline = time.time() + 60 * a.minutes
    start = time.time()
    rnd = 0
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
            if p.returncode != 0:
                path = os.path.join(out_dir, "failures", "seed-%d-%s.log" % (seed, os.path.basename(exe)))
                with open(path, "w") as f:
                    f.write(p.stdout + p.stderr)
                if not any(s == seed for _, s in failures):
                    failures.append(("(see %s)" % path, seed))
        rnd += 1
        print("campaign: round %d (seed %d) done, %.1f min, %d cases so far, %d failures"
              % (rnd, seed, (time.time() - start) / 60, sum(cases.values()), len(failures)), flush=True)
    print("\ncampaign: %d rounds, seeds %d..%d, %.1f minutes, batch %d" % (rnd, a.seed, a.seed + rnd - 1,
                                                                      (time.time() - start) / 60, a.batch))
    for prop in sorted(cases):
        top = ", ".join("%s %d" % (k, v) for k, v in classes[prop].most_common(8))
        print("  %-4s %8d cases   classes: %s" % (prop, cases[prop], top or "-"))
    print("  failures: %d%s" % (len(failures), "".join("\n    %s with seed %d" % f for f in failures)))
    return 1 if failures else 0

if __name__ == "__main__":
    sys.exit(main())
