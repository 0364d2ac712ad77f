#!/usr/bin/python3
"""Builds the certification evidence bundle from this run.

    scripts/evidence.py [--profile quick|full] [--out DIR] [--seed N] [--stages LIST]
    scripts/evidence.py --merge DIR DIR ... --out DIR
    scripts/evidence.py --write-docs DIR   the results section of docs/evidence.md from a bundle
    scripts/evidence.py --verify DIR     exit 0: intact (whatever its verdict); 1: tampered or incomplete

Builds what it needs, runs every stage (tests, properties, fuzz, proofs,
coverage, mcdc, mutation, timing), and writes evidence/<commit>/ (or --out):
evidence.json (validated against docs/evidence.schema.json), index.html (opened
in headless Chromium, screenshot kept), the artefacts, and manifest.json with
the SHA-256 of every other file. Exit 0 only when the verdict passes: every
requirement of docs/requirements.toml has all its items passing in this
bundle and nothing failed; otherwise exit 1 naming each failing or orphaned
requirement and each test that names an unknown id. Exit 2: bad usage.
docs/evidence.md describes every file and field. Runs with Debian's python3
(python3-jsonschema, python3-junitparser, python3-jinja2).
"""
import argparse
import datetime
import json
import os
import re
import shutil
import subprocess
import sys
import time
import traceback

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from evidence_lib import browser, bundle, diff, gsn, html, mutation, mutation_record, safety, schemata, techniques  # noqa: E402
from evidence_lib import requirements as rq  # noqa: E402
from evidence_lib import stages as st  # noqa: E402

STAGES = ("tests", "properties", "fuzz", "proofs", "coverage", "mcdc", "mutation", "timing")
PROFILES = {
    "quick": {"campaign_minutes": 0.5, "campaign_batch": 100, "fuzz_seconds": 15, "fuzz_seed_inputs": 64, "mutants": 8, "mutation_minutes": 6,
              "bench_reps": 1, "bench_quick": True},
    "full": {"gcovr": True, "mutation_tests": "covering", "mutation_engine": "schemata", "mutation_oracle": True, "campaign_minutes": 20.0, "campaign_batch": 300, "fuzz_seconds": 600, "mutants": 0, "mutation_minutes": 0,
             "bench_reps": 9, "bench_quick": False},
}


def say(msg):
    print("evidence: " + msg, flush=True)


def unchanged_since(start_hash, when):
    """The run's line numbers name the sources as they were when it began:
    a core file edited meanwhile (the per-test coverage tree is built from
    the checkout) makes them name other lines, so the run stops."""
    if mutation.source_hash() != start_hash:
        raise st.StageError("the core's sources changed while the mutation run was going (%s): its mutants and "
                            "coverage no longer name the same lines; run it again on an unchanged checkout" % when)


def stage_mutation(r, prof, seed, shard, ids=None, files=None, resume=()):
    start_hash = mutation.source_hash()
    hashes = mutation.file_hashes()
    ms = mutation.all_mutants()
    for k, m in enumerate(ms):
        m["number"] = k + 1  # the schema's switch value: the mutant's place in the whole population
    if files:
        rx = re.compile(files)
        ms = [m for m in ms if rx.search(m["file"])]
        if not ms:
            raise st.StageError("--mutation-files %r matches no file of the core" % files)
    eq = mutation.equivalents(ms)
    if ids:
        by_id = {m["id"]: m for m in ms}
        unknown = [i for i in ids if i not in by_id]
        if unknown:
            raise st.StageError("no such mutant in the current source: " + ", ".join(unknown))
        chosen = [by_id[i] for i in ids if i not in eq]
        selection = "the %d mutants named by --mutant, of the core's %d" % (len(ids), len(ms))
    elif prof["mutants"]:
        chosen = mutation.sample([m for m in ms if m["id"] not in eq], prof["mutants"], seed)
        selection = "a fixed sample of %d of the core's %d mutants (seed %d)" % (len(chosen), len(ms), seed)
    else:
        i, n = shard
        chosen = [m for k, m in enumerate(ms) if k % n == i and m["id"] not in eq]
        selection = "all %d mutants%s%s" % (len(ms), " of the files matching %r" % files if files else "",
                                             "" if n == 1 else ", shard %d/%d (%d)" % (i, n, len(chosen)))
    mdir = os.path.join(r.out, "mutation")
    logdir = os.path.join(mdir, "logs")
    os.makedirs(logdir, exist_ok=True)
    # What a later run needs to resume this one (--mutation-resume).
    bundle.write_json(os.path.join(mdir, "run.json"), {"commit": st.commit_info()[0], "source_sha256": start_hash,
                                                       "file_sha256": hashes, "files": files or "",
                                                       "shard": list(shard), "selection": selection})
    t0 = time.time()
    engine = prof.get("mutation_engine", "classic")
    flags = mutation.SCHEMATA_FLAGS if engine == "schemata" else mutation.MUTATION_FLAGS
    bdir, baseline = mutation.prepare(os.path.join(r.out, "logs", "mutation-prepare.log"), oracle=prof.get("mutation_oracle", False),
                                      flags=flags)
    cap = mutation.test_cap(baseline)
    r.commands.append({"cmd": "mutation: copy the tree, build it with %s and run the kill suite unmutated" % flags, "exit": 0,
                       "seconds": round(time.time() - t0, 1), "log": "logs/mutation-prepare.log"})
    cov, numbers = None, None
    if prof.get("mutation_tests") == "covering":
        t0 = time.time()
        # With the oracle in the kill suite, its tests get per-test coverage
        # too (the mcdc-oracle tree): without it each joined every
        # selection, the exact mesh test's 12 s in every survivor's suite.
        preset = "mcdc-oracle" if prof.get("mutation_oracle") else "mcdc"
        st.build(r, preset, mutation.TARGETS)
        cbdir = os.path.join(st.ROOT, "build", preset)
        cov = mutation.test_coverage(cbdir, st.instrumented_objects(cbdir, st.PER_TEST_OBJECTS), os.path.join(cbdir, "per-test"),
                                     st.need("llvm-cov-19"), st.need("llvm-profdata-19"))
        numbers = mutation.kill_tests(bdir)
        # kill-suite tests the coverage tree lacks (the oracle's) join every selection
        cov["absent"] = sorted(set(numbers) - set(cov["names"]))
        bundle.write_json(os.path.join(mdir, "test-coverage.json"), cov)
        cov["instrumented_set"] = set(cov["instrumented"])
        targets = mutation.test_targets(bdir)
        names_by_number = {v: k for k, v in numbers.items()}
        r.commands.append({"cmd": "mutation: each kill-suite test alone in the mcdc tree, the lines it executes", "exit": 0,
                           "seconds": round(time.time() - t0, 1)})
        say("mutation: per-test coverage of %d tests in %.0f s (%d without a profile, %d not in the coverage tree)"
            % (cov["tests"], time.time() - t0, len(cov["no_profile"]), len(cov["absent"])))
        unchanged_since(start_hash, "before the per-test coverage was read")
    carried = {}
    if resume:
        try:
            carried = mutation.carried_kills(resume, chosen, numbers if numbers is not None else mutation.kill_tests(bdir),
                                             hashes, logdir)
        except ValueError as e:
            raise st.StageError(str(e))
        say("mutation: %d kills carried from the stopped runs in %s" % (len(carried), ", ".join(resume)))
        with open(os.path.join(mdir, "progress.jsonl"), "a") as pf:
            for res in carried.values():
                pf.write(json.dumps(res) + "\n")
    plan = []
    for m in chosen:
        if m["id"] in carried:
            continue
        if cov is None:
            plan.append((m, "all", None))
        else:
            how, nums = mutation.selection_for(m, cov, numbers)
            plan.append((m, how, nums))
    held, seconds = set(), {}
    if engine == "schemata":
        # Every mutant to run written into one build (schemata.py); the
        # ones no switch can hold go to the classic runner after it.
        t0 = time.time()
        switch = [m for m, how, _ in plan if how != "none"]
        originals = {}
        for f in sorted({m["file"] for m in switch}):
            with open(os.path.join(mutation.TREE, f), encoding="utf-8") as fh:  # the run's copy, not the checkout
                originals[f] = fh.read()
        slog = os.path.join(r.out, "logs", "mutation-schemata-build.log")
        held, left_out = schemata.build(switch, originals, mutation.TREE, schemata.cmake_build(bdir, mutation.TARGETS), slog)
        t1 = time.time()
        ulog = os.path.join(r.out, "logs", "mutation-schemata-unswitched.log")
        with open(ulog, "w") as lf:
            status, killer = mutation.kill_suite(bdir, lf, 10 * cap, None, env=mutation.unswitched_env())
        with open(ulog, encoding="utf-8", errors="replace") as lf:
            seconds = mutation.test_seconds(lf.read())
        if status != "survived":
            raise st.StageError("the kill suite fails on the schematized core with no mutant chosen (%s %s): no mutant could be "
                                "judged by the schema (logs/mutation-schemata-unswitched.log)" % (status, killer))
        cap = max(cap, mutation.test_cap(time.time() - t1))
        r.commands.append({"cmd": "mutation: build the schematized tree (%d of %d mutants behind a switch) and run the kill suite "
                                  "with none chosen" % (len(held), len(switch)), "exit": 0,
                           "seconds": round(time.time() - t0, 1), "log": "logs/mutation-schemata-build.log"})
        say("mutation: schemata hold %d of %d mutants (built in %.0f s, the unswitched suite passed in %.0f s); %d go to the "
            "classic runner" % (len(held), len(switch), t1 - t0, time.time() - t1, len(switch) - len(held)))
    results = dict(carried)
    deadline = time.time() + 60 * prof["mutation_minutes"] if prof["mutation_minutes"] else None
    # the switched mutants first (nothing to build), then the classic ones
    passes = [True, False] if held else [False]
    done = 0
    for switched in passes:
        if not switched and held:
            schemata.restore(mutation.TREE, originals)
            with open(os.path.join(r.out, "logs", "mutation-schemata-restore.log"), "w") as lf:
                p = subprocess.run(["cmake", "--build", bdir, "-j2", "--target", *mutation.TARGETS], stdout=lf,
                                   stderr=subprocess.STDOUT)
            if p.returncode != 0:
                raise st.StageError("the restored tree does not build (logs/mutation-schemata-restore.log)")
        # The mutants whose tests are known first, the whole-suite ones last:
        # under a time budget the budget buys the most verdicts.
        order = {"none": 0, "covering": 1, "confirm": 2, "all": 3}
        for m, how, nums in sorted(plan, key=lambda t: order[t[1]]):
            if m["id"] in results or (switched and m["number"] not in held):
                continue
            if deadline and time.time() > deadline:
                break
            if how == "none":  # no test executes the line: none can observe the mutant
                res = dict(m, status="survived", seconds=0.0, killed_by="", tests="none: no test executes this line", engine="none")
            elif switched:
                res = mutation.run_switched(m, bdir, logdir, mutation.cap_for(nums, seconds, cap), numbers=nums)
                res["tests"] = "all" if how == "all" else "the %d that execute this line" % len(nums)
                if how == "confirm" and res["status"] == "survived":
                    first = res["seconds"]
                    res = mutation.run_switched(m, bdir, logdir, cap)
                    res["seconds"] = round(res["seconds"] + first, 1)
                    res["tests"] = "all, after surviving the %d that execute this line" % len(nums)
            elif cov is None:
                res = mutation.run_one(m, bdir, logdir, cap)
                res["tests"] = "all"
            else:
                build = mutation.targets_for(nums, names_by_number, targets) if nums else None
                res = mutation.run_one(m, bdir, logdir, cap, numbers=nums, targets=build)
                res["tests"] = "all" if how == "all" else "the %d that execute this line" % len(nums)
                res["built"] = "all" if build is None else " ".join(build)
                if how == "confirm" and res["status"] == "survived":
                    first = res["seconds"]
                    res = mutation.run_one(m, bdir, logdir, cap)
                    res["seconds"] = round(res["seconds"] + first, 1)
                    res["tests"] = "all, after surviving the %d that execute this line" % len(nums)
                    res["built"] = "all"
            done += 1
            say("mutation: %d/%d %s %s (%.0f s, %s tests, %s)" % (done, len(chosen), res["id"], res["status"], res["seconds"],
                                                                 res["tests"].split(":")[0], res["engine"]))
            results[m["id"]] = res
            with open(os.path.join(mdir, "progress.jsonl"), "a") as pf:  # what a stopped run still leaves
                pf.write(json.dumps(res) + "\n")
        if deadline and time.time() > deadline:
            say("mutation: time budget spent after %d of %d mutants" % (done, len(chosen)))
            break
    results = [results[m["id"]] for m in chosen if m["id"] in results]
    not_run = len(chosen) - len(results)
    for m in ms:
        if m["id"] in eq and ((not prof["mutants"] and not ids) or m in chosen or m["id"] in (ids or [])):
            results.append(dict(m, status="equivalent", argument=eq[m["id"]].get("argument", ""), seconds=0.0))
    out = bundle.mutation_summary(results)
    out.update({"selection": selection, "operators": sorted({m["operator"] for m in ms}), "population": len(ms),
                "not_run": not_run, "kill_suite": "ctest " + " ".join(mutation.KILL_CTEST),
                "suite_seconds_unmutated": round(baseline, 1), "suite_cap_seconds": round(cap, 1), "build_flags": flags,
                "source_sha256": start_hash, "engine": engine, "files": files or "",
                "shard": [shard[0], shard[1]] if not (prof["mutants"] or ids) else None, "chosen": len(chosen),
                "engines": {e: sum(m.get("engine") == e for m in results) for e in ("schemata", "classic", "none")},
                "carried": {"mutants": len(carried), "commits": sorted({c["carried_from"]["commit"] for c in carried.values()})},
                "survivors": [m["id"] for m in results if m["status"] == "survived"]})
    bundle.write_json(os.path.join(mdir, "mutants.json"), results)
    return out


def run_stages(a, out):
    prof = dict(PROFILES[a.profile])
    if a.mutants is not None:
        prof["mutants"] = a.mutants
    if a.mutation_minutes is not None:
        prof["mutation_minutes"] = a.mutation_minutes
    if a.mutation_tests:
        prof["mutation_tests"] = a.mutation_tests
    if a.mutation_engine:
        prof["mutation_engine"] = a.mutation_engine
    r = st.Runner(out)
    commit, dirty = st.commit_info()
    ev = {"schema_version": bundle.SCHEMA_VERSION, "commit": commit, "dirty": dirty, "profile": a.profile,
          "made": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"), "seed": a.seed,
          "machines": [st.machine()], "stages": {}}
    target = dict(techniques.load()["target"])
    target.update({k: v for k, v in (("sil", a.sil), ("pl", a.pl)) if v is not None})
    ev["techniques"] = {"target": target}  # the declared target; the verdict fills in the matrix
    wanted = a.stages.split(",") if a.stages else list(STAGES)
    for w in wanted:
        if w not in STAGES:
            raise SystemExit("evidence: unknown stage %r (stages: %s)" % (w, ", ".join(STAGES)))
    say("bundle %s, profile %s, stages %s" % (out, a.profile, ", ".join(wanted)))
    for name in STAGES:
        if name not in wanted:
            continue
        t0 = time.time()
        say("stage %s ..." % name)
        try:
            if name == "tests":
                res = st.stage_tests(r, prof)
            elif name == "properties":
                res = st.stage_properties(r, prof, a.seed)
            elif name == "fuzz":
                res = st.stage_fuzz(r, prof, a.seed)
            elif name == "proofs":
                res = st.stage_proofs(r, prof)
            elif name == "coverage":
                res = st.stage_coverage(r, prof)
            elif name == "mcdc":
                res = st.stage_mcdc(r, prof)
            elif name == "mutation":
                res = stage_mutation(r, prof, a.seed, a.mutation_shard, a.mutant, a.mutation_files, a.mutation_resume or ())
            else:
                res = st.stage_timing(r, prof)
            status, msg = "pass", ""
            problem = res.pop("_problem", None)
            if problem:
                status, msg = "fail", problem
        except st.StageError as e:
            res, status, msg = None, "error", str(e)
        except Exception as e:  # a bug in a stage is an error of that stage, never a pass
            res, status, msg = None, "error", "%s: %s" % (type(e).__name__, e)
            with open(os.path.join(out, "logs", "stage-%s-traceback.log" % name), "w") as f:
                f.write(traceback.format_exc())
        dt = time.time() - t0
        ev["stages"][name] = {"status": status, "seconds": round(dt, 1), "message": msg}
        say("stage %s: %s in %.0f s%s" % (name, status, dt, (": " + msg) if msg else ""))
        if res is None:
            continue
        if name in ("coverage", "mcdc"):
            cov = ev.setdefault("coverage", {"goals": html.GOALS})
            if name == "coverage":
                cov.update(res)  # "source" (llvm-cov), and "gcovr" in the full profile
            else:
                cov["mcdc"] = res
        else:
            ev[name] = res
    ev["mutation_records"] = full_run_records()
    ev["_commands"] = r.commands
    return ev


def full_run_records():
    """The recorded full mutation runs judged against the current source
    (mutation_record.py), one summary per scope the case argues."""
    out = {}
    records = None
    for scope in mutation_record.SCOPES:
        try:
            records = mutation_record.load() if records is None else records
            out[scope] = mutation_record.judge(records, scope)
        except (OSError, ValueError, KeyError, mutation_record.RecordError) as e:
            out[scope] = {"scope": scope, "status": "fail", "detail": "the records in docs/mutation-runs cannot be read: "
                          "%s: %s" % (type(e).__name__, e)}
    return out


def record_run(d, rejudged, name):
    """docs/mutation-runs/NAME.json from a merged full run's bundle d and the
    --mutant bundles that judged its survivors again."""
    evs = []
    for x in [d, *rejudged]:
        problems = bundle.verify(x)
        if problems:
            raise mutation_record.RecordError("%s does not verify: %s" % (x, problems[0]))
        with open(os.path.join(x, "evidence.json")) as f:
            evs.append(json.load(f))
    rec = mutation_record.record(evs[0], evs[1:])
    os.makedirs(mutation_record.RUNS, exist_ok=True)
    path = os.path.join(mutation_record.RUNS, name + ".json")
    with open(path, "w", encoding="utf-8") as f:
        json.dump(rec, f, indent=1, sort_keys=True)
        f.write("\n")
    return path, rec


def finish(ev, out, commands, reqdata, extra_manifest=None, req_path=rq.TOML):
    """Verdict, evidence.json (schema-checked), index.html, the browser check,
    manifest.json. Returns the exit code."""
    shutil.copy(req_path, os.path.join(out, "requirements.toml"))
    shutil.copy(safety.TOML, os.path.join(out, "safety.toml"))
    shutil.copy(techniques.TOML, os.path.join(out, "techniques.toml"))
    if os.path.exists(safety.REVIEWED):
        shutil.copy(safety.REVIEWED, os.path.join(out, "reviewed.toml"))
    bundle.verdict(ev, reqdata)
    try:
        bundle.validate(ev)
    except Exception as e:
        ev["verdict"]["pass"] = False
        ev["verdict"]["reasons"].append("evidence.json does not follow its schema: %s" % getattr(e, "message", e))
    bundle.write_json(os.path.join(out, "evidence.json"), ev)
    html.render(ev, out)
    t0 = time.time()
    try:
        b = browser.check(os.path.join(out, "index.html"), os.path.join(out, "index.png"))
        problems = []
        if b["console_messages"]:
            problems.append("index.html wrote to the console: %s" % " | ".join(b["console_messages"][:3]))
        if b["rows"] != len(ev["requirements"]) or b["script_rows"] != len(ev["requirements"]):
            problems.append("index.html shows %s rows (its script counted %s), not one per requirement (%d)"
                            % (b["rows"], b["script_rows"], len(ev["requirements"])))
        ev["stages"]["browser"] = {"status": "fail" if problems else "pass", "seconds": round(time.time() - t0, 1),
                                   "message": "; ".join(problems) or "%d rows, no console message, screenshot index.png (%s)"
                                   % (b["rows"], b["chromium"])}
    except (browser.BrowserError, OSError, subprocess.SubprocessError) as e:
        ev["stages"]["browser"] = {"status": "error", "seconds": round(time.time() - t0, 1), "message": str(e)}
    # The assurance case's page, in the browser too.
    t0 = time.time()
    try:
        gsn.write(ev, reqdata, out)
        c = browser.check_case(os.path.join(out, "case.html"), os.path.join(out, "case.png"))
        problems = []
        if c["console_messages"]:
            problems.append("case.html wrote to the console: %s" % " | ".join(c["console_messages"][:3]))
        if c["rows"] != ev["case"]["nodes"] or c["script_rows"] != ev["case"]["nodes"]:
            problems.append("case.html shows %s node rows (its script counted %s), not one per node (%d)"
                            % (c["rows"], c["script_rows"], ev["case"]["nodes"]))
        ev["stages"]["case"] = {"status": "fail" if problems else "pass", "seconds": round(time.time() - t0, 1),
                                "message": "; ".join(problems) or "case.gsn.yaml, case.svg, case.html (%d nodes, top goal %s), "
                                "screenshot case.png" % (c["rows"], "open" if ev["case"]["top_open"] else "supported")}
    except (browser.BrowserError, OSError, subprocess.SubprocessError) as e:
        ev["stages"]["case"] = {"status": "error", "seconds": round(time.time() - t0, 1), "message": str(e)}
    # The browser results are part of the verdict: judge again, write again.
    bundle.verdict(ev, reqdata)
    bundle.write_json(os.path.join(out, "evidence.json"), ev)
    html.render(ev, out)
    gsn.write(ev, reqdata, out)
    with open(os.path.join(out, "techniques.html"), "w", encoding="utf-8") as f:
        f.write(techniques.page(techniques.judge(ev, techniques.load(), ev["techniques"]["target"]), ev))
    manifest = {"commit": ev["commit"], "dirty": ev["dirty"], "profile": ev["profile"], "made": ev["made"],
                "machines": ev["machines"], "tools": st.tool_versions(), "build_flags": st.build_flags(),
                "commands": commands, "python": sys.version.split()[0]}
    manifest.update(extra_manifest or {})
    bundle.seal(out, manifest)
    v = ev["verdict"]
    say("wrote %s: %d files, verdict %s (%d of %d requirements pass)" % (out, len(bundle.bundle_files(out)) + 1,
        "PASS" if v["pass"] else "FAIL", v["passing"], v["requirements"]))
    for reason in v["reasons"]:
        say("  " + reason)
    return 0 if v["pass"] else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("--profile", choices=sorted(PROFILES), default="quick")
    ap.add_argument("--out", help="the bundle folder (default evidence/<commit>)")
    ap.add_argument("--seed", type=int, default=1, help="property campaign, fuzzing and mutation sample seed")
    ap.add_argument("--stages", help="comma-separated subset of: " + ", ".join(STAGES) + " (a partial bundle fails)")
    ap.add_argument("--mutants", type=int, help="mutation: a fixed sample of this many (overrides the profile; 0: all)")
    ap.add_argument("--mutation-minutes", type=float, help="mutation: time budget in minutes (overrides the profile; 0: none)")
    ap.add_argument("--mutation-shard", default="0/1",
                    help="full profile: run shard I of N of the mutants, 0 <= I < N (e.g. 1/8), as campaign.py --shard counts")
    ap.add_argument("--mutation-resume", action="append", metavar="DIR",
                    help="mutation: carry the kills of the stopped run whose --out was DIR, or of a file that "
                         "--keep-stopped wrote, for the files unchanged since (repeatable); its survivors and timed-out "
                         "kills are judged again")
    ap.add_argument("--mutation-files", metavar="REGEX", help="mutation: only the mutants of the core's files matching REGEX")
    ap.add_argument("--mutation-engine", choices=("schemata", "classic"),
                    help="mutation: build every mutant into one schematized tree and choose each at run time (default of the "
                         "full profile), or build each mutant alone (classic, default of the quick profile)")
    ap.add_argument("--mutation-tests", choices=("covering", "all"),
                    help="mutation: run each mutant against the tests that execute its line (default of the full profile)"
                         " or against the whole kill suite (default of the quick profile)")
    ap.add_argument("--mutant", action="append", metavar="ID",
                    help="mutation: run this mutant (file:line:column:operator, as mutants.json names it); repeatable, "
                         "replaces the sample (to re-judge survivors after a fix)")
    ap.add_argument("--merge", nargs="+", metavar="DIR", help="merge bundles of one commit into --out")
    ap.add_argument("--verify", metavar="DIR", help="re-check every hash, the schema and the verdict of a bundle")
    ap.add_argument("--diff", nargs=2, metavar=("A", "B"),
                    help="compare bundle B with bundle A: a Markdown summary (requirements, coverage, MC/DC, mutation "
                         "score, timing, tests added, lost or failing) on standard output")
    ap.add_argument("--record-run", metavar="DIR", help="write docs/mutation-runs/NAME.json from the merged bundle of a "
                    "full mutation run (with --rejudged and --record-name)")
    ap.add_argument("--rejudged", nargs="*", default=[], metavar="DIR",
                    help="with --record-run: bundles of --mutant runs that judged the run's survivors again")
    ap.add_argument("--record-name", default="file-formats", help="with --record-run or --keep-stopped: the file name")
    ap.add_argument("--keep-stopped", nargs="+", metavar="DIR",
                    help="keep the kills of stopped full mutation runs (their bundle directories) with the source, in "
                         "docs/mutation-runs/stopped/NAME.json (NAME from --record-name), for --mutation-resume on another "
                         "machine")
    ap.add_argument("--write-docs", metavar="DIR", help="rewrite the results section of docs/evidence.md from a bundle")
    ap.add_argument("--note", default="", help="with --write-docs: a remark printed with the results (e.g. how it was run)")
    ap.add_argument("--sil", type=int, choices=(1, 2, 3, 4), help="the technique matrix's IEC 61508-3 SIL (default: docs/techniques.toml's, 2)")
    ap.add_argument("--pl", choices=tuple("abcde"), help="the technique matrix's ISO 13849-1 PL (default: docs/techniques.toml's, d)")
    a = ap.parse_args()
    if a.out:
        a.out = os.path.abspath(a.out)
    try:
        i, n = (int(x) for x in a.mutation_shard.split("/"))
        if not 0 <= i < n:
            raise ValueError
        a.mutation_shard = (i, n)
    except ValueError:
        ap.error("--mutation-shard must be I/N with 0 <= I < N (shards count from 0, as campaign.py --shard)")
    reqdata = rq.load_or_report("evidence")
    if reqdata is None:
        return 2
    if a.diff:
        try:
            before, after = (diff.load(d) for d in a.diff)
        except (OSError, ValueError) as e:
            print("evidence: diff: %s" % e, file=sys.stderr)
            return 2
        sys.stdout.write(diff.markdown(diff.compare(before, after)))
        return 0
    if a.verify:
        problems = bundle.verify(a.verify, reqdata)
        if problems:
            for p in problems:
                print("evidence: verify: %s" % p)
            print("evidence: verify: %s FAILS (%d problems)" % (a.verify, len(problems)))
            return 1
        with open(os.path.join(a.verify, "evidence.json")) as f:
            ev = json.load(f)
        print("evidence: verify: %s: every hash, the schema and the verdict check out (the bundle's verdict: %s)"
              % (a.verify, "PASS" if ev["verdict"]["pass"] else "FAIL"))
        return 0
    if a.record_run:
        try:
            path, rec = record_run(a.record_run, a.rejudged, a.record_name)
        except (OSError, ValueError, mutation_record.RecordError) as e:
            print("evidence: record-run: %s" % e, file=sys.stderr)
            return 1
        s = mutation_record.judge([dict(rec, name=a.record_name)], next(iter(mutation_record.SCOPES)))
        print("evidence: wrote %s (%d mutants of %d files, commit %s); against the current source: %s: %s"
              % (os.path.relpath(path, rq.ROOT), len(rec["mutants"]), len(rec["sources"]), rec["commit"][:12], s["status"],
                 s["detail"]))
        return 0
    if a.keep_stopped:
        try:
            kept = mutation.keep_stopped(a.keep_stopped)
        except ValueError as e:
            print("evidence: keep-stopped: %s" % e, file=sys.stderr)
            return 1
        os.makedirs(mutation.STOPPED, exist_ok=True)
        path = os.path.join(mutation.STOPPED, a.record_name + ".json")
        with open(path, "w", encoding="utf-8") as f:
            f.write(mutation.stopped_text(kept))
        print("evidence: wrote %s: %s" % (os.path.relpath(path, rq.ROOT), "; ".join(
            "%d kills of %d verdicts on %s" % (len(p["kills"]), p["judged"], p["commit"][:12]) for p in kept["parts"])))
        return 0
    if a.write_docs:
        problems = bundle.verify(a.write_docs)
        if problems:
            print("evidence: %s does not verify: %s" % (a.write_docs, problems[0]), file=sys.stderr)
            return 1
        html.write_results(a.write_docs, os.path.join(rq.ROOT, "docs", "evidence.md"), a.note)
        print("evidence: docs/evidence.md results rewritten from %s" % a.write_docs)
        return 0
    if a.merge:
        if not a.out:
            ap.error("--merge needs --out")
        evs = []
        for d in a.merge:
            problems = bundle.verify(d)
            if problems:
                print("evidence: merge: %s does not verify: %s" % (d, problems[0]), file=sys.stderr)
                return 1
            with open(os.path.join(d, "evidence.json")) as f:
                evs.append(json.load(f))
        try:
            ev = bundle.merge(evs)
        except bundle.BundleError as e:
            print("evidence: merge: %s" % e, file=sys.stderr)
            return 1
        if os.path.exists(a.out):
            shutil.rmtree(a.out)
        os.makedirs(a.out)
        for k, d in enumerate(a.merge):
            bundle.copy_tree(d, os.path.join(a.out, "parts", str(k + 1)))
            shutil.copy(os.path.join(d, "manifest.json"), os.path.join(a.out, "parts", str(k + 1), "manifest.json"))
        # One JUnit file of every part's tests (each part's suite kept whole).
        import junitparser
        merged = junitparser.JUnitXml()
        for k, d in enumerate(a.merge):
            p = os.path.join(d, "tests", "junit.xml")
            if os.path.exists(p):
                x = junitparser.JUnitXml.fromfile(p)
                for suite in ([x] if isinstance(x, junitparser.TestSuite) else list(x)):
                    suite.name = "part %d: %s" % (k + 1, suite.name)
                    merged.add_testsuite(suite)
        if len(merged):
            os.makedirs(os.path.join(a.out, "tests"), exist_ok=True)
            merged.write(os.path.join(a.out, "tests", "junit.xml"))
            ev["tests"]["junit"] = "tests/junit.xml"
        ev["made"] = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
        ev["stages"] = {k: v for k, v in ev["stages"].items() if not k.startswith("browser") and k != "case"}
        # Judged by the requirement set the parts were judged by (one commit, one set).
        req_path = os.path.join(a.merge[0], "requirements.toml")
        reqdata = rq.load(req_path)
        return finish(ev, a.out, [{"cmd": "merge " + " ".join(a.merge), "exit": 0, "seconds": 0}], reqdata,
                      {"merged_from": [os.path.abspath(d) for d in a.merge]}, req_path)
    commit, _ = st.commit_info()
    # Absolute: ctest resolves --output-junit against the build tree, and
    # other tools against their own working directories.
    out = os.path.abspath(a.out or os.path.join(rq.ROOT, "evidence", commit))
    if os.path.exists(out):
        shutil.rmtree(out)
    os.makedirs(out)
    t0 = time.time()
    ev = run_stages(a, out)
    commands = ev.pop("_commands")
    code = finish(ev, out, commands, reqdata, {"seconds": round(time.time() - t0, 1)})
    say("total %.1f min" % ((time.time() - t0) / 60))
    return code


if __name__ == "__main__":
    sys.exit(main())
