#!/usr/bin/python3
"""The evidence tool's own tests and negative controls (ctest: evidence:*).

    tests/evidence_test.py CASE

Each case builds a synthetic bundle from the real requirement set
(docs/requirements.toml) in which every item passes, checks that its verdict
passes (the positive control), then breaks one thing and checks that the
verdict, --verify or --merge sees it. The bundles go through the same code
as scripts/evidence.py's (bundle.verdict, bundle.seal, bundle.verify,
bundle.merge, html.render, the browser check)."""
import concurrent.futures
import copy
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from evidence_lib import browser, bundle, gsn, html, mutation, mutation_record, safety  # noqa: E402
from evidence_lib import requirements as rq  # noqa: E402

REQ = rq.load()
EVIDENCE = [sys.executable, os.path.join(ROOT, "scripts", "evidence.py")]


def fail(msg):
    print("evidence_test FAILED: " + msg)
    sys.exit(1)


def synthetic(seed=1, cases=10):
    """An evidence record in which every item of every requirement passes."""
    tests, props, fuzz, proofs = {}, {}, {}, {}
    for name in ("unit:a move of exactly the guard bound is an incremental update", "cli:hostile:deadline"):
        tests[name] = "pass"  # named by the technique matrix (docs/techniques.toml)
    for r in REQ["requirement"]:
        for k in ("tests", "negative"):
            for name in r.get(k, []):
                tests[name.replace("*", "x")] = "pass"
        for p in r.get("properties", []):
            props[p] = {"title": p, "cases": cases, "classes": {"a class": cases}, "failures": []}
        for t in r.get("fuzz", []):
            fuzz[t] = {"executions": 100 * cases, "exec_per_s": 10.0, "seconds": 10.0 * cases, "corpus": 5, "coverage": 50,
                       "features": 80, "findings": [], "status": "pass", "message": ""}
        for o in r.get("proofs", []):
            proofs[o] = {"name": o, "file": "proofs/%s.smt2" % o, "prover": "z3", "queries": 1, "expected": "unsat",
                         "result": "unsat"}
    ev = {"schema_version": 1, "commit": "0" * 40, "dirty": False, "profile": "quick", "made": "2026-12-16T00:00:00+00:00",
          "seed": seed, "machines": [{"cpu": "test cpu", "cores": 2, "memory_bytes": 1 << 30, "os": "test"}],
          "stages": {k: {"status": "pass", "seconds": 1.0, "message": ""}
                     for k in ("tests", "properties", "fuzz", "proofs", "coverage", "mcdc", "mutation", "timing")},
          "tests": bundle.summarize_tests([{"name": n, "status": s, "seconds": 0.1} for n, s in sorted(tests.items())]),
          "properties": {"seeds": [seed], "properties": props,
                         "negative_controls": [{"name": "negative P0 (a planted bug)", "falsified": True, "after_cases": 3,
                                                "shrinks": 1}]},
          "fuzz": {"targets": fuzz}, "proofs": {"z3": "Z3 version test", "cvc5": "cvc5 version test",
                                                     "obligations": list(proofs.values())},
          "timing": {"command": "scripts/bench.sh", "machine": {"cpu": "test cpu"}, "report": "bench.md",
                     "tables": [{"heading": gsn.TIMING_HEADING, "columns": ["workload", "measured worst us",
                                                                           "predicted, per cycle us", gsn.TIMING_COLUMN],
                                 "rows": [["paper, every link moving", "3.4", "11.3", "yes"],
                                          ["crowded, spread", "40.0", "90.0", "yes"]]}]},
          "mutation_records": {gsn.MUTATION_SCOPE: {"scope": gsn.MUTATION_SCOPE, "status": "pass", "score": 1.0,
                                                    "detail": "a synthetic full run: every mutant killed"}}}
    return ev


def judged(ev):
    ev = copy.deepcopy(ev)
    v = bundle.verdict(ev, REQ)
    bundle.validate(ev)
    return ev, v


def positive_control():
    ev, v = judged(synthetic())
    if not v["pass"]:
        fail("the all-passing synthetic bundle does not pass: %s" % v["reasons"][:3])
    return ev


def write_bundle(ev, out):
    os.makedirs(out, exist_ok=True)
    shutil.copy(rq.TOML, os.path.join(out, "requirements.toml"))
    with open(os.path.join(out, "artefact.txt"), "w") as f:
        f.write("an artefact of seed %d\n" % ev["seed"])
    bundle.write_json(os.path.join(out, "evidence.json"), ev)
    html.render(ev, out)
    bundle.seal(out, {"commit": ev["commit"], "dirty": False, "profile": ev["profile"], "made": ev["made"],
                      "machines": ev["machines"], "commands": []})


def case_orphaned():
    """A requirement whose only test is removed is orphaned; the verdict fails.
    The requirement verified by tests alone with the fewest tests is chosen
    (one, where there is such a requirement), and all its tests are removed."""
    positive_control()
    candidates = [r for r in REQ["requirement"] if r.get("tests") and not any(
        r.get(k) for k in ("properties", "fuzz", "proofs", "negative"))]
    if not candidates:
        fail("no requirement is verified by tests alone: the control has nothing to orphan")
    target = min(candidates, key=lambda r: len(r["tests"]))
    ev = synthetic()
    patterns = [rq.pattern(t) for t in target["tests"]]
    ev["tests"] = bundle.summarize_tests([c for c in ev["tests"]["cases"] if not any(p.match(c["name"]) for p in patterns)])
    ev, v = judged(ev)
    r = next(r for r in ev["requirements"] if r["id"] == target["id"])
    if r["verdict"] != "orphaned" or v["pass"]:
        fail("%s with its only test removed: verdict %s, bundle %s" % (target["id"], r["verdict"], v["pass"]))
    if not any(target["id"] in x and "orphaned" in x for x in v["reasons"]):
        fail("the reasons do not name %s as orphaned: %s" % (target["id"], v["reasons"]))
    print("ok: %s orphaned when its %s (%s) removed; verdict FAIL: %s"
          % (target["id"], "only test is" if len(target["tests"]) == 1 else "%d tests are" % len(target["tests"]),
             ", ".join(target["tests"]), [x for x in v["reasons"] if target["id"] in x][0]))


def case_failing_property():
    positive_control()
    ev = synthetic()
    ev["properties"]["properties"]["P3"]["failures"] = [{"seed": 7, "log": "x"}]
    ev, v = judged(ev)
    bad = [r["id"] for r in ev["requirements"] if r["verdict"] == "fail"]
    if v["pass"] or "REQ-IDX-3" not in bad:
        fail("a failing P3 did not fail REQ-IDX-3 (failing: %s)" % bad)
    print("ok: a failure of P3 fails %s; verdict FAIL" % ", ".join(bad))


def case_unknown_id():
    positive_control()
    ev = synthetic()
    ev["tests"]["cases"].append({"name": "unit:REQ-NOPE-99 a test that names an id nobody wrote", "status": "pass",
                                 "seconds": 0.0})
    ev, v = judged(ev)
    if v["pass"] or not ev["unknown_ids"] or ev["unknown_ids"][0]["id"] != "REQ-NOPE-99":
        fail("a test naming REQ-NOPE-99 was not reported: %s" % ev["unknown_ids"])
    print("ok: %s" % [x for x in v["reasons"] if "REQ-NOPE-99" in x][0])


def case_failing_test():
    positive_control()
    ev = synthetic()
    ev["tests"]["cases"][0]["status"] = "fail"
    ev["tests"] = bundle.summarize_tests(ev["tests"]["cases"])
    ev, v = judged(ev)
    if v["pass"]:
        fail("a failing test left the verdict passing")
    print("ok: a failing test (%s) fails the verdict" % ev["tests"]["cases"][0]["name"])


def case_stage_error():
    """A missing tool is an error of the stage that needs it, never a pass."""
    positive_control()
    ev = synthetic()
    ev["stages"]["mcdc"] = {"status": "error", "seconds": 0.0, "message": "clang++-19 not found (scripts/setup.sh installs it)"}
    ev, v = judged(ev)
    if v["pass"] or not any("clang++-19" in x for x in v["reasons"]):
        fail("a stage error left the verdict passing")
    print("ok: %s" % [x for x in v["reasons"] if "mcdc" in x][0])


def case_negative_not_falsified():
    positive_control()
    ev = synthetic()
    ev["properties"]["negative_controls"][0]["falsified"] = False
    ev, v = judged(ev)
    if v["pass"]:
        fail("a negative control that was not falsified left the verdict passing")
    print("ok: a negative control that passed fails the verdict")


def case_verify_tampering():
    ev = positive_control()
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "b")
        write_bundle(ev, out)
        if bundle.verify(out, REQ):
            fail("a fresh bundle does not verify: %s" % bundle.verify(out, REQ))
        rc = subprocess.run(EVIDENCE + ["--verify", out], capture_output=True, text=True).returncode
        if rc != 0:
            fail("--verify of a fresh bundle exited %d" % rc)
        for rel in ("artefact.txt", "evidence.json", "index.html"):
            t = os.path.join(d, "t-" + rel)
            shutil.copytree(out, t)
            p = os.path.join(t, rel)
            with open(p, "rb") as f:
                data = bytearray(f.read())
            data[len(data) // 2] ^= 0x01
            with open(p, "wb") as f:
                f.write(data)
            r = subprocess.run(EVIDENCE + ["--verify", t], capture_output=True, text=True)
            if r.returncode != 1 or rel not in r.stdout:
                fail("one byte changed in %s: --verify exited %d: %s" % (rel, r.returncode, r.stdout))
            print("ok: one byte changed in %s: %s" % (rel, r.stdout.strip().splitlines()[0]))
        # Half-written: no manifest.
        h = os.path.join(d, "half")
        shutil.copytree(out, h)
        os.remove(os.path.join(h, "manifest.json"))
        r = subprocess.run(EVIDENCE + ["--verify", h], capture_output=True, text=True)
        if r.returncode != 1:
            fail("a bundle without manifest.json verified")
        # An added file.
        x = os.path.join(d, "extra")
        shutil.copytree(out, x)
        with open(os.path.join(x, "smuggled.txt"), "w") as f:
            f.write("x")
        r = subprocess.run(EVIDENCE + ["--verify", x], capture_output=True, text=True)
        if r.returncode != 1 or "smuggled.txt" not in r.stdout:
            fail("an added file was not reported")
        # A verdict edited to PASS with its hashes recomputed: the results say otherwise.
        v = os.path.join(d, "forged")
        bad = copy.deepcopy(ev)
        bad["properties"]["properties"]["P3"]["failures"] = [{"seed": 1}]
        bundle.verdict(bad, REQ)
        bad["verdict"]["pass"] = True
        write_bundle(bad, v)
        r = subprocess.run(EVIDENCE + ["--verify", v], capture_output=True, text=True)
        if r.returncode != 1 or "verdict" not in r.stdout:
            fail("a forged verdict was not caught: %s" % r.stdout)
        print("ok: a half-written bundle, an added file and a forged verdict fail --verify")


def case_merge():
    with tempfile.TemporaryDirectory() as d:
        parts = []
        for seed, cases in ((1, 10), (2, 25)):
            ev, v = judged(synthetic(seed, cases))
            out = os.path.join(d, "seed%d" % seed)
            write_bundle(ev, out)
            parts.append((out, ev))
        m = os.path.join(d, "merged")
        r = subprocess.run(EVIDENCE + ["--merge", parts[0][0], parts[1][0], "--out", m], capture_output=True, text=True)
        if r.returncode != 0:
            fail("merge exited %d: %s %s" % (r.returncode, r.stdout[-2000:], r.stderr[-2000:]))
        with open(os.path.join(m, "evidence.json")) as f:
            me = json.load(f)
        for k, p in me["properties"]["properties"].items():
            want = sum(e["properties"]["properties"][k]["cases"] for _, e in parts)
            if p["cases"] != want:
                fail("property %s: merged %d cases, the parts have %d" % (k, p["cases"], want))
        for k, t in me["fuzz"]["targets"].items():
            want = sum(e["fuzz"]["targets"][k]["executions"] for _, e in parts)
            if t["executions"] != want:
                fail("fuzz %s: merged %d executions, the parts have %d" % (k, t["executions"], want))
        if me["properties"]["seeds"] != [1, 2] or len(me["machines"]) != 2:
            fail("seeds %s, machines %d" % (me["properties"]["seeds"], len(me["machines"])))
        if bundle.verify(m, REQ):
            fail("the merged bundle does not verify: %s" % bundle.verify(m, REQ))
        # Different commits do not merge.
        ev3, _ = judged(synthetic(3))
        ev3["commit"] = "1" * 40
        o3 = os.path.join(d, "other")
        write_bundle(ev3, o3)
        r = subprocess.run(EVIDENCE + ["--merge", parts[0][0], o3, "--out", os.path.join(d, "no")], capture_output=True,
                           text=True)
        if r.returncode == 0 or "different commits" not in r.stderr:
            fail("bundles of two commits merged")
        # Mutation shards: the two halves of one run add up, and only all the
        # shards of one N over one file selection make a whole run.
        def shard(i, n, ids, source="s" * 64, not_run=0):
            ms = [{"id": "src/core/a.cpp:%d:5:cmp" % k, "file": "src/core/a.cpp", "line": k, "operator": "cmp",
                   "status": "killed" if k % 3 else "survived", "engine": "schemata"} for k in ids]
            rec = dict(bundle.mutation_summary(ms), selection="all 6 mutants, shard %d/%d (%d)" % (i, n, len(ids)),
                       source_sha256=source, not_run=not_run, population=6, files="", chosen=len(ids) + not_run)
            if i == 0:
                del rec["files"]  # a record without the fields: its shard read from the selection text
                rec.pop("shard", None)
            else:
                rec["shard"] = [i, n]
            return rec
        def merged_mutation(*recs, expect_fail=None, stage_only=False):
            # In-process through bundle.merge, the code --merge runs (its
            # command line is run above): each part a judged, schema-valid
            # bundle's evidence, round-tripped through JSON as --merge reads it.
            evs = []
            for rec in recs:
                ev, _ = judged(synthetic(1, 10))
                ev["mutation"] = rec
                if stage_only:  # a bundle of the mutation stage alone, as a shard's
                    for k in ("tests", "properties", "fuzz", "proofs", "coverage", "timing"):
                        ev.pop(k, None)
                    ev["stages"] = {"mutation": {"status": "pass", "seconds": 1.0, "message": ""}}
                bundle.validate(ev)
                evs.append(json.loads(json.dumps(ev)))
            try:
                merged = bundle.merge(evs)
            except bundle.BundleError as e:
                if expect_fail and expect_fail in str(e):
                    return None
                fail("mutation merge refused: %s" % e)
            if expect_fail:
                fail("mutation merge should fail with %r, but merged" % expect_fail)
            bundle.verdict(merged, REQ)
            try:
                bundle.validate(merged)
            except Exception as e:  # noqa: BLE001 (jsonschema's ValidationError)
                fail("the merged bundle does not follow the schema: %s" % getattr(e, "message", e))
            return merged["mutation"]
        whole = merged_mutation(shard(0, 2, [0, 2, 4]), shard(1, 2, [1, 3, 5]), stage_only=True)
        if (whole["killed"], whole["survived"], whole["shards_complete"], whole["survivors"]) != \
                (4, 2, True, ["src/core/a.cpp:0:5:cmp", "src/core/a.cpp:3:5:cmp"]) or len(whole["parts"]) != 2 \
                or whole["chosen"] != 6:
            fail("two shards of one run merged into %s" % {k: whole[k] for k in ("killed", "survived", "shards_complete", "survivors")})
        half = merged_mutation(shard(0, 2, [0, 2, 4]), shard(0, 2, [0, 2, 4]))
        if half["shards_complete"] or half["killed"] != 2:
            fail("one shard twice was taken for a whole run: %s" % half)
        stopped = merged_mutation(shard(0, 2, [0, 2, 4]), shard(1, 2, [1, 3], not_run=1))
        if stopped["shards_complete"] or stopped["not_run"] != 1:
            fail("a shard that did not finish was taken for a whole run: %s" % stopped)
        merged_mutation(shard(0, 2, [0, 2, 4]), shard(1, 2, [1, 3, 5], source="t" * 64), expect_fail="different core sources")
        print("ok: merged cases %s, seeds %s; two commits refused; mutation shards 0/2 + 1/2 make a whole run (4 killed, "
              "2 survived), one shard twice or a stopped shard do not, two sources are refused"
              % ({k: p["cases"] for k, p in sorted(me["properties"]["properties"].items())[:3]}, me["properties"]["seeds"]))


def case_browser():
    ev = positive_control()
    with tempfile.TemporaryDirectory() as d:
        write_bundle(ev, d)
        b = browser.check(os.path.join(d, "index.html"), os.path.join(d, "index.png"))
        n = len(REQ["requirement"])
        if b["console_messages"] or b["rows"] != n or b["script_rows"] != n or not os.path.getsize(os.path.join(d, "index.png")):
            fail("index.html in chromium: %s (want %d rows, no console message)" % (b, n))
        # Negative control: a page with a script error is caught.
        with open(os.path.join(d, "index.html"), encoding="utf-8") as f:
            page = f.read()
        with open(os.path.join(d, "broken.html"), "w", encoding="utf-8") as f:
            f.write(page.replace("document.body.dataset.requirements", "document.body.dataset.nothing.requirements"))
        bb = browser.check(os.path.join(d, "broken.html"))
        if not bb["console_messages"]:
            fail("a page whose script throws showed no console message")
        print("ok: %d rows, no console message, screenshot %d bytes; a throwing script is caught: %s"
              % (b["rows"], os.path.getsize(os.path.join(d, "index.png")), bb["console_messages"][0][-90:]))


def case_mutation_selection():
    """The full profile's test selection (mutation.selection_for): a mutant
    runs the tests that execute its line, plus every test that wrote no
    profile; the whole suite where the coverage argument does not hold, or
    after them where it holds in part (a survivor of its tests is run
    again on the whole suite)."""
    lcov = "\n".join(["SF:%s/src/core/a.cpp" % ROOT, "DA:10,3", "DA:11,0", "DA:12,0", "end_of_record",
                      "SF:%s/src/core/b.h" % ROOT, "DA:5,1", "end_of_record"])
    seen, ran = mutation.lcov_lines(lcov)
    if seen != {"src/core/a.cpp:10", "src/core/a.cpp:11", "src/core/a.cpp:12", "src/core/b.h:5"} or \
            ran != {"src/core/a.cpp:10", "src/core/b.h:5"}:
        fail("lcov_lines read %s / %s" % (sorted(seen), sorted(ran)))
    cov = {"instrumented_set": seen, "by_line": {"src/core/a.cpp:10": ["t1", "t3"], "src/core/b.h:5": ["t2"]},
           "no_profile": []}
    numbers = {"t1": 1, "t2": 2, "t3": 3, "t4": 4}

    def m(f, line, source="x = y + 1;"):
        return {"file": f, "line": line, "source": source}
    cases = [
        (m("src/core/a.cpp", 10), ("covering", [1, 3]), "a line two tests execute"),
        (m("src/core/a.cpp", 11), ("none", []), "an instrumented line no test executes"),
        (m("src/core/a.cpp", 13), ("all", None), "a line the coverage build did not instrument"),
        (m("src/core/b.h", 5), ("confirm", [2]), "a header line (inline code): its tests, then all if it survives"),
        (m("src/core/b.h", 6), ("all", None), "a header line the coverage build did not instrument"),
        (m("src/core/a.cpp", 10, "constexpr double k = 2.0;"), ("confirm", [1, 3]), "a constexpr line"),
        (m("src/core/a.cpp", 11, "constexpr double k = 2.0;"), ("all", None), "a constexpr line no counted test executes"),
    ]
    for mut, want, what in cases:
        got = mutation.selection_for(mut, cov, numbers)
        if got != want:
            fail("%s: selected %s, not %s" % (what, got, want))
    # A test that wrote no profile joins every selection, and a line no
    # profiled test runs is then not skipped.
    cov2 = dict(cov, no_profile=["t4"])
    if mutation.selection_for(m("src/core/a.cpp", 10), cov2, numbers) != ("covering", [1, 3, 4]):
        fail("a test without a profile was left out of a selection")
    if mutation.selection_for(m("src/core/a.cpp", 11), cov2, numbers) != ("covering", [4]):
        fail("a line was skipped although a test without a profile might run it")
    # A kill-suite test the coverage tree does not have (the oracle's)
    # joins every selection, as a test without a profile does.
    if mutation.selection_for(m("src/core/a.cpp", 10), dict(cov, absent=["t2"]), numbers) != ("covering", [1, 2, 3]):
        fail("a test the coverage tree lacks was left out of a selection")
    if mutation.selection_for(m("src/core/a.cpp", 11), dict(cov, absent=["t2"]), numbers) != ("covering", [2]):
        fail("a line was skipped although a test the coverage tree lacks might run it")
    # A covering test the mutation tree does not have: the whole suite.
    if mutation.selection_for(m("src/core/a.cpp", 10), cov, {"t1": 1}) != ("all", None):
        fail("a covering test missing from the mutation tree was dropped silently")
    # What is built for a selection: the executables its tests run, or all
    # of the suite's when one of them runs a script.
    names_by_number = {1: "t1", 2: "t2", 3: "t3", 4: "layout"}
    targets = {"t1": "octoguard_unit_tests", "t2": "octoguard_cli", "t3": None, "layout": ""}
    if mutation.targets_for([1, 4], names_by_number, targets) != ["octoguard_unit_tests"]:
        fail("a test that runs no executable of ours added a target or meant building everything")
    if mutation.targets_for([1, 2], names_by_number, targets) != ["octoguard_cli", "octoguard_unit_tests"]:
        fail("the targets of two tests are not the two executables they run")
    if mutation.targets_for([1, 3], names_by_number, targets) is not None:
        fail("a test that runs a script did not mean building every executable")
    print("ok: %d selections as argued; a test without a profile joins every selection; a missing covering test "
          "means the whole suite; a script's test means building everything" % (len(cases) + 3))


def case_mutants_apply():
    """Every mutant of the current source applies to it and changes it (a
    drop of a statement holding a string literal once took its text from
    the masked line: 65 such mutants could not apply and would have made
    the mutation stage an error)."""
    ms = mutation.all_mutants()
    texts = {}
    for m in ms:
        if m["file"] not in texts:
            with open(os.path.join(ROOT, m["file"]), encoding="utf-8") as f:
                texts[m["file"]] = f.read()
        try:
            out = mutation.apply(m, texts[m["file"]])
        except ValueError as e:
            fail(str(e))
        if out == texts[m["file"]]:
            fail("mutant %s changes nothing (%r -> %r)" % (m["id"], m["from"], m["to"]))
    # The check can fail: a mutant whose text is not at its place is refused.
    wrong = dict(ms[0], **{"from": ms[0]["from"] + "@"})
    try:
        mutation.apply(wrong, texts[wrong["file"]])
        fail("a mutant that does not match its source was applied")
    except ValueError:
        pass
    # A statement that declares through a macro of the OG_TRY family is never
    # dropped (the schema's block would hide the name it declares and fail
    # the whole file's schema); a plain call beside it is.
    declaring = [m["id"] for m in ms if m["operator"] == "drop" and re.match(r"\s*OG_\w*TRY\b", m["source"])]
    if declaring:
        fail("drops of declaring macros: %s" % ", ".join(declaring[:3]))
    # Nor is the last line of a statement written over two (it would not compile alone).
    sample = mutation.mutants_of("sample.cpp", "int f() {\n  OG_CASE_TRY(x, g(1));\n  h(x);\n  x = x +\n      k(x);\n"
                                               "  return x;\n}\n")
    drops = [m["line"] for m in sample if m["operator"] == "drop"]
    if drops != [3]:
        fail("the sample's drops are on lines %s, expected line 3 alone (h(x);)" % drops)
    print("ok: all %d mutants of %d files apply and change their source; a mismatched one is refused; no declaring "
          "macro and no statement's continuation line is dropped" % (len(ms), len(texts)))


def stale_equivalents(entries, mutants):
    """The entries of docs/mutation-equivalent.toml that no longer name a
    mutant of the current source whose line reads their `source`, each with
    where that source line is now (if it is on one line of its file)."""
    by_id = {m["id"]: m for m in mutants}
    out = []
    for e in entries:
        m = by_id.get(e["id"])
        if m is not None and m["source"] == e.get("source", "").strip():
            continue
        path = os.path.join(ROOT, e["id"].split(":")[0])
        lines = open(path, encoding="utf-8").read().split("\n") if os.path.exists(path) else []
        now = [i + 1 for i, line in enumerate(lines) if line.strip() == e.get("source", "").strip()]
        out.append("%s (its source is now on line %s)" % (e["id"], ", ".join(map(str, now)) or "none"))
    return out


def case_equivalents_current():
    """Every mutant argued equivalent still names a mutant of the current
    source, on a line that still reads as the argument's `source`: an edit
    that moves or changes the line makes the entry stale (the runner then
    runs the mutant again, and the argument, kept by hand, would no longer be
    listed), so it fails here with where the line went."""
    with open(mutation.EQUIVALENT, "rb") as f:
        entries = tomllib.load(f).get("mutant", [])
    ms = mutation.all_mutants()
    stale = stale_equivalents(entries, ms)
    if stale:
        fail("stale entries of docs/mutation-equivalent.toml: " + "; ".join(stale))
    # The check can fail: an entry moved one line down is seen.
    e = dict(entries[0])
    f, line, rest = e["id"].split(":", 2)
    e["id"] = "%s:%d:%s" % (f, int(line) + 1, rest)
    if not stale_equivalents([e], ms):
        fail("an entry moved one line was not seen as stale")
    print("ok: all %d entries of docs/mutation-equivalent.toml name a mutant of the current source on its line; "
          "an entry moved one line is seen" % len(entries))


def case_mutation_schemata():
    """The schema's switch and the source agree: every mutant of
    tests/mutation/schemata_sample.cpp that the schema holds prints, when
    chosen by OCTOGUARD_MUTANT in the one schematized build, exactly what
    the same mutant written into the source prints (or fails as it does);
    unset, the schema prints what the unmutated sample prints. The places
    where no switch may stand (a constexpr, a template argument, a case
    label) are left to the classic runner, by the pre-filter or by the
    compiler's errors (schemata.build's loop). An array bound may hold a
    switch: g++ makes it a variable-length array, which behaves as the
    mutated constant does."""
    from evidence_lib import schemata
    rel = "tests/mutation/schemata_sample.cpp"
    with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
        text = f.read()
    ms = mutation.mutants_of(rel, text)
    for k, m in enumerate(ms):
        m["number"] = k + 1
    gxx = shutil.which("g++") or fail("g++ not found")
    work = tempfile.mkdtemp(prefix="og-schemata-")

    def compile_(src, exe):
        p = subprocess.run([gxx, "-std=c++20", "-O0", "-D_GLIBCXX_ASSERTIONS", "-o", exe, src], capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr

    def run(exe, number=None, args=()):
        env = dict(os.environ)
        env.pop(schemata.ENV, None)
        if number is not None:
            env[schemata.ENV] = str(number)
        try:
            p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=5, env=env)
            return p.returncode, p.stdout
        except subprocess.TimeoutExpired:
            return "timeout", ""

    try:
        src = os.path.join(work, rel)
        os.makedirs(os.path.dirname(src))
        exe = os.path.join(work, "schema")
        held, left_out = schemata.build(ms, {rel: text}, work, lambda: compile_(src, exe), os.path.join(work, "build.log"))
        if compile_(src, exe)[0] != 0:
            fail("the schematized sample does not compile")
        with open(os.path.join(work, "orig.cpp"), "w") as f:
            f.write(text)
        if compile_(os.path.join(work, "orig.cpp"), os.path.join(work, "orig"))[0] != 0:
            fail("the sample does not compile")
        unmutated = run(os.path.join(work, "orig"))
        if run(exe) != unmutated or run(exe, 0) != unmutated:
            fail("the schema with no mutant chosen does not print what the sample prints")
        by_number = {m["number"]: m for m in ms}

        # The classic mutants, each the sample with its mutant written in,
        # compiled as copies in a few translation units (one namespace and
        # one entry per mutant, chosen by the driver's argument, each run in
        # its own process): the headers are parsed once per unit, not once
        # per mutant. A unit that does not compile is split until the mutant
        # that does not compile is found and reported.
        includes = [ln for ln in text.split("\n") if ln.startswith("#include")]

        def copy_of(n):
            body = "\n".join(ln for ln in mutation.apply(by_number[n], text).split("\n")
                             if not ln.startswith("#include"))
            if body.count("int main() {") != 1:
                fail("mutant %s: the sample's entry is not one 'int main() {'" % by_number[n]["id"])
            # main is the sample's last function: its closing brace is the
            # last one, before which Main gets main's implicit return 0 (a
            # mutant may drop the sample's own).
            end = body.rindex("}")
            body = body[:end] + "  return 0;\n" + body[end:]
            return "namespace m%d {\n%s\n}  // namespace m%d\n" % (n, body.replace("int main() {", "int Main() {"), n)

        def unit(ns):
            base = os.path.join(work, "u%d-%d" % (ns[0], len(ns)))
            with open(base + ".cpp", "w") as f:
                f.write("\n".join(includes) + "\n#include <cstdlib>\n")
                f.write("".join(copy_of(n) for n in ns))
                f.write("int main(int argc, char** argv) {\n  const int n = argc > 1 ? std::atoi(argv[1]) : 0;\n")
                f.write("".join("  if (n == %d) return m%d::Main();\n" % (n, n) for n in ns))
                f.write("  return 99;\n}\n")
            code, log = compile_(base + ".cpp", base)
            if code == 0:
                return {n: (0, "", run(base, args=[str(n)])) for n in ns}
            if len(ns) == 1:
                return {ns[0]: (code, log, None)}
            return {**unit(ns[:len(ns) // 2]), **unit(ns[len(ns) // 2:])}

        order = sorted(held)
        with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
            classics = {}
            for part in pool.map(unit, [order[k::4] for k in range(4) if order[k::4]]):
                classics.update(part)
        outputs, differ = {}, 0
        for n in sorted(held):
            m = by_number[n]
            code, log, classic = classics[n]
            if code != 0:
                fail("mutant %s is in the schema but does not compile in the source:\n%s" % (m["id"], log[-2000:]))
            chosen = run(exe, n)
            if classic != chosen:
                fail("mutant %s: the source prints %r, the schema's switch %r" % (m["id"], classic, chosen))
            outputs[n] = classic
            differ += classic != unmutated
        # Each construct the sample holds for the purpose is where it must be.
        def held_on(pattern):
            """The held mutants whose text lies inside `pattern` where the line holds it."""
            out = []
            for n in held:
                m = by_number[n]
                line = text.split("\n")[m["line"] - 1]
                at = line.find(pattern)
                if at >= 0 and at < m["column"] <= at + len(pattern):
                    out.append(m["id"])
            return out
        for must_not in ("constexpr int kBound = 4", "v[i] = i * 2 + 1", "case 1:", "std::array<int, 3>", "Sum<3>"):
            if held_on(must_not):
                fail("the schema holds %s, where no run-time switch may stand" % held_on(must_not))
        for must in ("acc.sum += v[i] * kScale +", "1.0 /* a comment inside */", "if (n >= 2 && name != \"skip\")",
                     "return n * 2 + budget", "flags[1] = 1;", "if (x > 0.0) return true;", "const Vec2 sum = p + q;",
                     "(k >> 1) & 1"):
            if not held_on(must):
                fail("the schema holds no mutant of %r" % must)
        if len(held) < 0.7 * len(ms):
            fail("the schema holds only %d of the sample's %d mutants" % (len(held), len(ms)))
        # The comparison can fail: two mutants whose outputs differ, one
        # judged by the other's switch, are told apart.
        a, b = next((x, y) for x in sorted(held) for y in sorted(held) if outputs[x] != outputs[y])
        if run(exe, b) == outputs[a]:
            fail("the comparison cannot tell mutant %d from mutant %d" % (a, b))
        print("ok: %d of the sample's %d mutants in one schematized build, each printing what the mutated source prints "
              "(%d differ from the unmutated output); %d left to the classic runner; a switched mutant is told apart"
              % (len(held), len(ms), differ, len(left_out)))
    finally:
        shutil.rmtree(work, ignore_errors=True)


def case_mutation_test_numbers():
    """The numbers the mutation runner selects tests by name those tests:
    in the build tree given (argv[2]), the kill suite's tests selected by
    mutation.selection_args(kill_tests numbers), all together and a spread
    of them one at a time, are exactly the tests named. ctest 3.25 numbers
    a filtered listing differently from what -I selects under the same
    filters; a runner that read the numbers there ran other tests."""
    import re
    bdir = sys.argv[2] if len(sys.argv) > 2 else fail("usage: evidence_test.py mutation-test-numbers BUILD_DIR")
    tests = mutation.kill_tests(bdir)
    if len(tests) < 50:
        fail("the kill suite of %s has only %d tests" % (bdir, len(tests)))

    def selected(numbers):
        out = subprocess.run(["ctest", "--test-dir", bdir, "-N", *mutation.selection_args(numbers)], capture_output=True,
                             text=True, check=True).stdout
        return sorted(mt.group(1).strip() for mt in re.finditer(r"^\s*Test\s+#\d+: (.+)$", out, re.M))

    if selected(list(tests.values())) != sorted(tests):
        fail("selecting every kill-suite test by its number does not select the kill suite")
    names = sorted(tests, key=tests.get)
    spread = names[::max(1, len(names) // 12)] + names[-3:]
    for name in spread:
        if selected([tests[name]]) != [name]:
            fail("test %r (number %d) selects %s" % (name, tests[name], selected([tests[name]])))
    # The check can fail: numbers one off name other tests, and it sees it.
    shifted = [tests[n] + 1 for n in spread]
    if selected(shifted) == sorted(spread):
        fail("numbers one off selected the same tests: the check cannot fail")
    filtered = {name: num for num, name in mutation.listing(bdir, *mutation.KILL_FILTER)}
    moved = sum(filtered[n] != tests[n] for n in tests)
    print("ok: the %d kill-suite tests are selected by their numbers, together and %d one at a time; numbers one off are "
          "seen; %d tests show another number in the filtered listing" % (len(tests), len(spread), moved))


def case_safety_trace():
    """The hazards, goals and assumptions (docs/safety.toml) trace to the
    requirements both ways; each kind of gap is caught."""
    sdata = safety.load()
    problems = safety.check(sdata, REQ)
    if problems:
        fail("the shipped trace has gaps: %s" % problems)
    plants = []

    def planted(what, edit, want):
        sd, rd = copy.deepcopy(sdata), copy.deepcopy(REQ)
        edit(sd, rd)
        got = safety.check(sd, rd)
        if not any(want in p for p in got):
            fail("%s was not caught (want %r): %s" % (what, want, got))
        plants.append("%s: %s" % (what, next(p for p in got if want in p)))

    planted("a requirement without goals", lambda sd, rd: rd["requirement"][0].pop("goals"),
            "%s traces to no safety goal" % REQ["requirement"][0]["id"])
    planted("a requirement naming an undeclared goal", lambda sd, rd: rd["requirement"][0].update(goals=["SG-99"]),
            "names goal SG-99")
    planted("a goal answering no hazard", lambda sd, rd: sd["goal"][0].update(hazards=[]), "answers no hazard")
    planted("a hazard no goal answers", lambda sd, rd: sd["hazard"].append(
        {"id": "HZ-99", "title": "planted", "text": "a planted hazard"}), "HZ-99 is answered by no safety goal")
    planted("an assumption without an owner", lambda sd, rd: sd["assumption"][0].pop("owner"), "has no owner")
    planted("an assumption no goal rests on", lambda sd, rd: sd["assumption"].append(
        {"id": "AS-99", "text": "planted", "owner": "nobody", "carried_by": "nothing"}), "AS-99 is an assumption no")
    planted("a goal resting on an undeclared assumption", lambda sd, rd: sd["goal"][0]["assumptions"].append("AS-98"),
            "rests on AS-98")
    print("ok: the trace is whole (%d hazards, %d goals, %d assumptions, %d requirements); %d planted gaps caught: %s"
          % (len(sdata["hazard"]), len(sdata["goal"]), len(sdata["assumption"]), len(REQ["requirement"]), len(plants),
             "; ".join(plants)))


def _case(ev):
    ev, v = judged(ev)
    return ev, v, gsn.build(ev, REQ, safety.load())


def case_case_structure():
    """The assurance case's structural checks pass on the shipped argument,
    and each planted fault is caught, by gsn.check and in the verdict."""
    ev, v, nodes = _case(synthetic())
    if gsn.check(nodes) or not v["pass"] or ev["case"]["top_open"]:
        fail("the all-passing case is not well-formed and supported: %s / %s" % (gsn.check(nodes), v["reasons"][:3]))
    caught = []

    def planted(what, edit, want):
        n = copy.deepcopy(nodes)
        edit(n)
        got = gsn.check(n)
        if not any(want in p for p in got):
            fail("%s was not caught (want %r): %s" % (what, want, got))
        caught.append("%s: %s" % (what, next(p for p in got if want in p)))
        return n

    planted("a dangling reference", lambda n: n["G_SG-1"]["supportedBy"].append("G_nowhere"), "dangling")
    planted("a dangling context", lambda n: n["G_SG-1"]["inContextOf"].append("A_nowhere"), "dangling")
    planted("a cycle", lambda n: n["G_REQ-GEO-1"]["supportedBy"].append("G_SG-1"), "cycle: ")
    planted("an unsupported goal", lambda n: n.update({"G_orphan_sub": {"kind": "goal", "text": "x", "supportedBy": [],
                                                                        "inContextOf": []}}) or
            n["G_SG-1"]["supportedBy"].append("G_orphan_sub"), "neither supported nor marked undeveloped")
    planted("a supported solution", lambda n: n["Sn_REQ-GEO-1_1"]["supportedBy"].append("G_REQ-GEO-2"),
            "is supported by something")
    planted("a second top goal", lambda n: n.update({"G_second": {"kind": "goal", "text": "x", "supportedBy": ["Sn_timing"],
                                                                  "inContextOf": []}}), "2 top goals")
    # The verdict sees a structural fault: the case built with a dangling link.
    real = gsn.build
    try:
        def broken(*a, **k):
            n = real(*a, **k)
            n["G_SG-2"]["supportedBy"].append("G_nowhere")
            return n
        gsn.build = broken
        _, vb = judged(synthetic())
    finally:
        gsn.build = real
    if vb["pass"] or not any("assurance case: G_SG-2 is supported by G_nowhere" in r for r in vb["reasons"]):
        fail("a dangling link left the verdict passing: %s" % vb["reasons"][:3])
    print("ok: the case is well-formed (%d nodes, %d goals, %d undeveloped, %d solutions); %d planted faults caught: %s; "
          "and in the verdict: %s" % (ev["case"]["nodes"], ev["case"]["goals"], ev["case"]["undeveloped_goals"],
                                      ev["case"]["solutions"], len(caught), "; ".join(caught),
                                      [r for r in vb["reasons"] if "G_nowhere" in r][0]))


def ancestors(nodes, nid):
    up, todo = set(), [nid]
    while todo:
        x = todo.pop()
        for pid, p in nodes.items():
            if x in p.get("supportedBy", []) and pid not in up:
                up.add(pid)
                todo.append(pid)
    return up


def case_case_inherited():
    """One failing test opens its solution and every goal above it, in the
    page and in the verdict; so do a timing row below its prediction and a
    bundle without timing. The undeveloped goals are shown and counted and
    open nothing."""
    ev, v, nodes = _case(synthetic())
    target = "REQ-MON-13"
    test = next(t for t in next(r for r in REQ["requirement"] if r["id"] == target)["tests"] if "*" not in t)
    bad = synthetic()
    for c in bad["tests"]["cases"]:
        if c["name"] == test:
            c["status"] = "fail"
    bad["tests"] = bundle.summarize_tests(bad["tests"]["cases"])
    ev2, v2, n2 = _case(bad)
    sol = [i for i, n in n2.items() if n["kind"] == "solution" and n["text"] == "tests: " + test]
    if len(sol) != 1:
        fail("no single solution for the test %r: %s" % (test, sol))
    sol = sol[0]
    up = ancestors(n2, sol)
    must = {"G_" + target, "S_SG-3", "G_SG-3", "G_HZ-2", "G_HZ-5", "S_hazards", "G_top"}
    if not must <= up:
        fail("the solution's ancestors lack %s" % (must - up))
    still_closed = sorted(i for i in up | {sol} if not n2[i]["open"])
    if still_closed:
        fail("a failing test left these open-by-inheritance nodes supported: %s" % still_closed)
    others = sorted(i for i, n in n2.items() if n["open"] and i not in up | {sol})
    if others:
        fail("nodes not above the failing test were opened: %s" % others[:5])
    if v2["pass"] or not any("the top goal is open" in r and sol in r for r in v2["reasons"]):
        fail("the verdict does not name the open case: %s" % v2["reasons"])
    with tempfile.TemporaryDirectory() as d:
        s = gsn.write(ev2, REQ, d)
        page = open(os.path.join(d, "case.html"), encoding="utf-8").read()
        for i in up | {sol}:
            if n2[i]["kind"] in ("goal", "strategy", "solution") and ('<tr class="node open" id="n-%s">' % i) not in page:
                fail("case.html does not show %s open" % i)
        if "Top goal: OPEN" not in page or s["open_solutions"] != 1:
            fail("case.html does not say the top goal is open (summary %s)" % s)
        yml = open(os.path.join(d, "case.gsn.yaml"), encoding="utf-8").read()
        if "%s:\n" % sol not in yml or "status: fail" not in yml or not os.path.getsize(os.path.join(d, "case.svg")):
            fail("case.gsn.yaml or case.svg lacks the open solution")
    # The late-warning branch: a workload whose measured worst exceeds its prediction.
    late = synthetic()
    late["timing"]["tables"][0]["rows"][1][-1] = "no"
    ev3, v3, n3 = _case(late)
    if not (n3["Sn_timing"]["open"] and n3["G_timing"]["open"] and n3["G_HZ-2"]["open"] and not v3["pass"]):
        fail("a prediction below the measured worst cycle left the timing branch supported")
    none = synthetic()
    none.pop("timing")
    ev4, v4, n4 = _case(none)
    if n4["Sn_timing"]["status"] != "missing" or not n4["G_top"]["open"] or v4["pass"]:
        fail("a bundle without timing left the timing branch supported")
    und = [i for i, n in nodes.items() if n.get("undeveloped")]
    if not und or any(nodes[i]["open"] for i in und) or nodes["G_top"]["open"] or nodes["G_top"]["undeveloped_below"] != len(und):
        fail("the undeveloped goals are not counted, or open their parents: %s" % und)
    print("ok: the failing test %r opens %s and its %d ancestors up to G_top (page and verdict); a late workload opens "
          "G_timing and G_HZ-2; a bundle without timing has Sn_timing missing; %d undeveloped goals (%s) are counted "
          "at the top and open nothing" % (test, sol, len(up), len(und), ", ".join(und)))


def case_case_browser():
    ev = positive_control()
    with tempfile.TemporaryDirectory() as d:
        s = gsn.write(ev, REQ, d)
        c = browser.check_case(os.path.join(d, "case.html"), os.path.join(d, "case.png"))
        if c["console_messages"] or c["rows"] != s["nodes"] or c["script_rows"] != s["nodes"] or \
                not os.path.getsize(os.path.join(d, "case.png")):
            fail("case.html in chromium: %s (want %d node rows, no console message)" % (c, s["nodes"]))
        page = open(os.path.join(d, "case.html"), encoding="utf-8").read()
        with open(os.path.join(d, "broken.html"), "w", encoding="utf-8") as f:
            f.write(page.replace("document.body.dataset.nodes", "document.body.dataset.nothing.nodes"))
        bb = browser.check_case(os.path.join(d, "broken.html"))
        if not bb["console_messages"]:
            fail("a case page whose script throws showed no console message")
        print("ok: case.html: %d node rows, no console message, case.svg %d bytes, screenshot %d bytes; a throwing "
              "script is caught: %s" % (c["rows"], os.path.getsize(os.path.join(d, "case.svg")),
                                        os.path.getsize(os.path.join(d, "case.png")), bb["console_messages"][0][-80:]))


def case_techniques():
    """The technique matrix: complete at the default target (SIL 2, PL d);
    removing one justification of a highly recommended row fails the
    verdict; an alternative's provision covers its group; another declared
    SIL changes which rows are highly recommended."""
    from evidence_lib import techniques
    tdata = techniques.load()
    ev, v = judged(synthetic())
    m = ev["techniques"]
    if m["open"] or not v["pass"] or m["target"] != {"sil": 2, "pl": "d"}:
        fail("the matrix is not complete at the default target: %s" % m)
    row = next(r for r in tdata["technique"] if r["table"] == "B.9" and r["ref"] == "1")
    if row["levels"][1] != "HR" or row.get("provided_by"):
        fail("the control's row (B.9 1) is no longer highly recommended with a justification alone")
    cut = copy.deepcopy(tdata)
    next(r for r in cut["technique"] if r["table"] == "B.9" and r["ref"] == "1").pop("justification")
    e2 = copy.deepcopy(synthetic())
    v2 = bundle.verdict(e2, REQ, tdata=cut)
    want = "technique matrix: B.9 1 Software module size limit"
    if v2["pass"] or not any(r.startswith(want) for r in v2["reasons"]):
        fail("removing B.9 1's justification left the verdict passing: %s" % v2["reasons"][:3])
    alt = copy.deepcopy(tdata)
    next(r for r in alt["technique"] if r["table"] == "A.2" and r["ref"] == "13b").pop("justification")
    m3 = techniques.judge(judged(synthetic())[0], alt)
    r13b = next(r for r in m3["rows"] if r["table"] == "A.2" and r["ref"] == "13b")
    if r13b["status"] != "by an alternative" or m3["open"]:
        fail("13b without its justification is not covered by 13a: %s" % r13b["status"])
    e4 = synthetic()
    e4["techniques"] = {"target": {"sil": 3, "pl": "e"}}
    e4, v4 = judged(e4)
    if e4["techniques"]["target"] != {"sil": 3, "pl": "e"} or \
            e4["techniques"]["highly_recommended"] == m["highly_recommended"]:
        fail("a declared SIL 3 did not change the matrix: %s" % e4["techniques"])
    print("ok: SIL 2 / PL d: %d techniques, %d highly recommended or required (%d provided, %d justified), none open; "
          "without B.9 1's justification: %s; 13b without its justification is covered by 13a; at SIL 3 / PL e %d rows "
          "are highly recommended or required, %d open" % (
              m["techniques"], m["highly_recommended"], m["provided"], m["justified"],
              next(r for r in v2["reasons"] if r.startswith(want))[:120], e4["techniques"]["highly_recommended"],
              len(e4["techniques"]["open"])))


def case_outdated():
    """Change impact: a requirement whose text changed is OUTDATED, its
    solutions stale and the verdict fails, until its fingerprint is reviewed;
    a goal's changed text outdates every requirement refining it."""
    sdata = safety.load()
    reviewed = safety.load_reviewed()
    if safety.outdated(REQ, sdata, reviewed):
        fail("the shipped requirements are not all reviewed: %s" % sorted(safety.outdated(REQ, sdata, reviewed)))
    changed = copy.deepcopy(REQ)
    target = changed["requirement"][3]
    target["text"] += " (planted change)"
    ev = synthetic()
    v = bundle.verdict(ev, changed, sdata, reviewed=reviewed)
    r = next(x for x in ev["requirements"] if x["id"] == target["id"])
    if v["pass"] or r["verdict"] != "outdated" or not any("%s is OUTDATED" % target["id"] in x for x in v["reasons"]):
        fail("a changed requirement text was not OUTDATED: %s" % r["verdict"])
    others = [x["id"] for x in ev["requirements"] if x["verdict"] == "outdated" and x["id"] != target["id"]]
    if others:
        fail("a change to %s outdated others too: %s" % (target["id"], others))
    nodes = gsn.build(ev, changed, sdata)
    stale = [i for i, n in nodes.items() if n["kind"] == "solution" and n.get("status") == "stale"]
    if not stale or not all(i.startswith("Sn_%s_" % target["id"]) for i in stale) or not nodes["G_top"]["open"]:
        fail("the OUTDATED requirement's solutions are not stale in the case: %s" % stale)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "reviewed.toml")
        shutil.copy(safety.REVIEWED, path)
        safety.write_reviewed(changed, sdata, [target["id"]], path)
        ev2 = synthetic()
        v2 = bundle.verdict(ev2, changed, sdata, reviewed=safety.load_reviewed(path))
        if not v2["pass"]:
            fail("after its review the changed requirement still fails: %s" % v2["reasons"][:2])
    goal = copy.deepcopy(sdata)
    g = next(x for x in goal["goal"] if x["id"] == "SG-3")
    g["text"] += " (planted change)"
    ev3 = synthetic()
    bundle.verdict(ev3, REQ, goal, reviewed=reviewed)
    by_goal = sorted(x["id"] for x in REQ["requirement"] if "SG-3" in x["goals"])
    got = sorted(x["id"] for x in ev3["requirements"] if x["verdict"] == "outdated")
    if got != by_goal:
        fail("a changed goal text outdated %s, not the requirements refining it %s" % (got, by_goal))
    print("ok: %s with a changed text is OUTDATED (%d stale solutions, the top goal open, verdict FAIL) and passes "
          "once reviewed; SG-3's changed text outdates %s" % (target["id"], len(stale), ", ".join(got)))


def case_diff():
    """--diff of two bundles prints the summary with the right counts."""
    a, _ = judged(synthetic(1))
    b = synthetic(2)
    names = [c["name"] for c in b["tests"]["cases"]]
    lost, failing = names[0], names[1]
    b["tests"]["cases"] = [c for c in b["tests"]["cases"] if c["name"] != lost]
    for c in b["tests"]["cases"]:
        if c["name"] == failing:
            c["status"] = "fail"
    b["tests"]["cases"] += [{"name": "unit:a new test %d" % k, "status": "pass", "seconds": 0.1} for k in range(2)]
    b["tests"] = bundle.summarize_tests(b["tests"]["cases"])
    b["timing"]["tables"][0]["rows"][0][1] = "3.9"
    b["commit"] = "1" * 40
    b, _ = judged(b)
    with tempfile.TemporaryDirectory() as d:
        for name, ev in (("a", a), ("b", b)):
            write_bundle(ev, os.path.join(d, name))
        r = subprocess.run(EVIDENCE + ["--diff", os.path.join(d, "a"), os.path.join(d, "b")], capture_output=True, text=True)
    if r.returncode != 0:
        fail("--diff exited %d: %s" % (r.returncode, r.stderr[-500:]))
    out = r.stdout
    changed = sorted(x["id"] for x in b["requirements"] if x["verdict"] != "pass")
    want = "%d requirement%s changed status; tests: 2 added, 1 lost, 1 newly failing, 0 newly passing" % (
        len(changed), "" if len(changed) == 1 else "s")
    if want not in out or "1 timing row changed" not in out or "`%s`" % lost not in out or "`%s`" % failing not in out:
        fail("--diff's summary lacks %r or the tests and the timing row: %s" % (want, out[:1500]))
    if not changed or any("| %s | pass |" % c not in out for c in changed):
        fail("--diff does not list the requirements that stopped passing (%s): %s" % (changed, out[:1500]))
    print("ok: --diff printed %r; the lost test, the failing test, %d requirement(s) that stopped passing and the "
          "timing row are listed" % (out.splitlines()[2], len(changed)))


def import_graph(folder):
    """{module: {modules of the package it imports}} of a package folder."""
    import ast
    mods = {f[:-3] for f in os.listdir(folder) if f.endswith(".py")}
    graph = {}
    for m in sorted(mods):
        with open(os.path.join(folder, m + ".py"), encoding="utf-8") as f:
            tree = ast.parse(f.read())
        deps = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                if node.module:
                    deps.add(node.module.split(".")[0])
                else:
                    deps |= {a.name for a in node.names}
        graph[m] = deps & mods
    return graph


def cycles(graph):
    found, colour = [], {}

    def dfs(n, path):
        colour[n] = 1
        for d in sorted(graph.get(n, ())):
            if colour.get(d) == 1:
                found.append(path[path.index(d):] + [d])
            elif d not in colour:
                dfs(d, path + [d])
        colour[n] = 2
    for n in sorted(graph):
        if n not in colour:
            dfs(n, [n])
    return found


def case_import_circle():
    """scripts/evidence_lib's modules import each other without a circle
    (any import, at the top or inside a function); a planted one is caught."""
    g = import_graph(os.path.join(ROOT, "scripts", "evidence_lib"))
    c = cycles(g)
    if c:
        fail("evidence_lib has import circles: %s" % ["->".join(x) for x in c])
    planted = dict(g, source=g.get("source", set()) | {"mutation"})
    pc = cycles(planted)
    if not pc:
        fail("a planted circle (source -> mutation -> source) was not caught")
    print("ok: %d modules, no import circle (mutation -> %s); a planted one is caught: %s"
          % (len(g), ", ".join(sorted(g["mutation"])), " -> ".join(pc[0])))


def case_another_python_first():
    """Another python3 first on the PATH, without the Debian packages (here:
    a link to Debian's with site-packages off, -S): the scripts run again
    under /usr/bin/python3 and work; the negative control (the re-run
    already spent) stops with the packages to install, not a traceback."""
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        other = os.path.join(d, "python3")
        os.symlink("/usr/bin/python3", other)
        env = {k: v for k, v in os.environ.items() if k != "OCTOGUARD_REEXEC"}
        p = subprocess.run([other, "-S", os.path.join(ROOT, "scripts", "requirements.py"), "--check"],
                           capture_output=True, text=True, env=env)
        if p.returncode != 0 or "running" not in p.stderr or "is current" not in p.stdout:
            fail("another python3 first: exit %d, %s %s" % (p.returncode, p.stdout[-300:], p.stderr[-600:]))
        q = subprocess.run([other, "-S", os.path.join(ROOT, "scripts", "evidence.py"), "--help"],
                           capture_output=True, text=True, env=env)
        if q.returncode != 0 or "--profile" not in q.stdout:
            fail("evidence.py --help under another python3: exit %d, %s" % (q.returncode, q.stderr[-600:]))
        n = subprocess.run([other, "-S", os.path.join(ROOT, "scripts", "requirements.py"), "--check"],
                           capture_output=True, text=True, env=dict(env, OCTOGUARD_REEXEC="1"))
        if n.returncode == 0 or "Traceback" in n.stderr or "python3-junitparser" not in n.stderr \
                or "scripts/setup.sh" not in n.stderr:
            fail("negative control: without the re-run the script did not stop with the packages to install: "
                 "exit %d, %s" % (n.returncode, n.stderr[-600:]))
    print("ok: under another python3 the scripts ran again with /usr/bin/python3; without it they name the packages "
          "(%s)" % n.stderr.strip().splitlines()[-1][:160])


def case_mutation_record():
    """The full mutation run's record against the source (mutation_record.py):
    pass with every file judged, the score at the goal and every survivor
    disposed of; stale when a file changed, until a later record judges that
    file again; fail below the goal or with a survivor left; missing without
    a record. record() refuses a shard, a dirty tree and a run left unfinished.
    In the case, a stale record opens its solution, the wrong-model goals and
    the top goal, and the verdict fails."""
    import hashlib
    with tempfile.TemporaryDirectory() as root:
        os.makedirs(os.path.join(root, "src", "io"))
        files = ["src/io/a.cpp", "src/io/b.cpp"]
        for f in files:
            with open(os.path.join(root, f), "w") as fh:
                fh.write("// %s\n" % f)
        sha = lambda f: hashlib.sha256(open(os.path.join(root, f), "rb").read()).hexdigest()  # noqa: E731
        ms = [{"id": "%s:%d:1:cmp" % (files[k % 2], k), "file": files[k % 2]} for k in range(100)]
        status = ["killed"] * 100
        status[3], status[4], status[5] = "survived", "survived", "stillborn"
        rec = {"name": "run", "commit": "c" * 40, "made": "2026-12-24T00:00:00+00:00", "sources": {f: sha(f) for f in files},
               "mutants": [{"id": m["id"], "status": st, "killed_by": "t"} for m, st in zip(ms, status)],
               "rejudged": [{"id": ms[3]["id"], "status": "killed", "killed_by": "unit:new", "commit": "d" * 40}]}
        eq = {ms[4]["id"]: {"argument": "same bits"}}
        j = lambda recs, e=eq: mutation_record.judge(recs, root=root, mutants=ms, eq=e)  # noqa: E731
        good = j([rec])
        want = 97 / (97 + 2 - 1)
        if good["status"] != "pass" or abs(good["score"] - want) > 1e-6 or good["killed"] != 97 or good["undisposed"]:
            fail("a complete record does not pass with score %.4f: %s" % (want, good))
        checks = []
        left = j([rec], {})
        if left["status"] != "fail" or left["undisposed"] != [ms[4]["id"]]:
            fail("a survivor neither killed again nor argued left the record passing: %s" % left)
        checks.append("a survivor left: " + left["detail"])
        low = dict(rec, mutants=[dict(m, status="survived") if k < 10 else m for k, m in enumerate(rec["mutants"])])
        lw = j([low], {})
        if lw["status"] != "fail" or lw["score"] >= mutation_record.GOAL:
            fail("a score below the goal passed: %s" % lw)
        checks.append("below the goal: " + lw["detail"])
        norec = j([])
        if norec["status"] != "missing":
            fail("no record is not missing")
        checks.append("no record: missing")
        with open(os.path.join(root, files[1]), "a") as fh:
            fh.write("// changed\n")
        st_ = j([rec])
        if st_["status"] != "stale" or st_["stale_files"] != [files[1]]:
            fail("a changed file left the record current: %s" % st_)
        checks.append("a changed file: " + st_["detail"])
        again = {"name": "b-again", "commit": "e" * 40, "made": "2026-12-25T00:00:00+00:00", "sources": {files[1]: sha(files[1])},
                 "mutants": [dict(m, status="killed") if m["id"] == ms[3]["id"] else m for m in rec["mutants"]
                             if m["id"].startswith(files[1])], "rejudged": []}
        sup = j([rec, again])
        if sup["status"] != "pass" or sup["runs"] != ["b-again@eeeeeeeeeeee", "run@cccccccccccc"]:
            fail("a later run of the changed file does not supersede the older run for that file: %s" % sup)
        checks.append("judged again: pass from " + ", ".join(sup["runs"]))
    # record() refuses what is not one whole, clean, finished run.
    head = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    one = {"profile": "full", "commit": head, "dirty": False, "made": "x",
           "mutation": {"mutants": [{"id": "src/io/json.cpp:1:1:cmp", "file": "src/io/json.cpp", "status": "killed"}],
                        "not_run": 0, "shard": [0, 1], "files": "src/io/"}}
    r = mutation_record.record(one)
    if list(r["sources"]) != ["src/io/json.cpp"] or len(r["sources"]["src/io/json.cpp"]) != 64:
        fail("record() does not hash the run's files as committed: %s" % r["sources"])
    for what, edit in (("a shard", lambda e: e["mutation"].update(shard=[0, 2])),
                       ("a dirty tree", lambda e: e.update(dirty=True)),
                       ("an unfinished run", lambda e: e["mutation"].update(not_run=3)),
                       ("a quick sample", lambda e: e.update(profile="quick"))):
        e = copy.deepcopy(one)
        edit(e)
        try:
            mutation_record.record(e)
            fail("record() took %s" % what)
        except mutation_record.RecordError as x:
            checks.append("record() refuses %s (%s)" % (what, x))
    # In the case and the verdict.
    ev = synthetic()
    ev["mutation_records"][gsn.MUTATION_SCOPE] = {"scope": gsn.MUTATION_SCOPE, "status": "stale", "detail": st_["detail"]}
    ev2, v2, n2 = _case(ev)
    opened = [i for i in ("Sn_mutation_io", "G_mutation_io", "G_SG-5", "G_HZ-4", "G_top") if not n2[i]["open"]]
    if opened or v2["pass"] or not any("Sn_mutation_io" in x for x in v2["reasons"]):
        fail("a stale record left %s supported or the verdict passing: %s" % (opened, v2["reasons"][:3]))
    none = synthetic()
    none.pop("mutation_records")
    _, v3, n3 = _case(none)
    if n3["Sn_mutation_io"]["status"] != "missing" or v3["pass"]:
        fail("a bundle without the record left the branch supported")
    # No run recorded at all: the goal is undeveloped, shown and counted, and opens nothing.
    unrec = synthetic()
    unrec["mutation_records"][gsn.MUTATION_SCOPE] = {"scope": gsn.MUTATION_SCOPE, "status": "missing",
                                                     "detail": norec["detail"]}
    ev4, v4, n4 = _case(unrec)
    if not n4["G_mutation_io"].get("undeveloped") or "Sn_mutation_io" in n4 or n4["G_SG-5"]["open"] or not v4["pass"] or \
            ev4["case"]["undeveloped_goals"] != ev2["case"]["undeveloped_goals"] + 1:
        fail("no recorded run is not an undeveloped goal that opens nothing: %s" % v4["reasons"][:3])
    print("ok: a complete record passes (score %.4f: 97 killed of 98 non-equivalent); %d controls caught: %s; a stale record "
          "opens Sn_mutation_io, G_mutation_io, G_SG-5, G_HZ-4 and G_top, and the verdict fails; a bundle without the "
          "judged record has it missing; with no run recorded G_mutation_io is undeveloped (%d undeveloped goals) and "
          "the verdict passes" % (good["score"], len(checks), "; ".join(checks), ev4["case"]["undeveloped_goals"]))


def case_mutation_record_current():
    """The shipped records judge every file of the file formats on the current
    source: the branch of the case that every bundle builds is supported."""
    s = mutation_record.judge(mutation_record.load())
    if s["status"] != "pass":
        fail("the full mutation record of the file formats is %s: %s" % (s["status"], s["detail"]))
    print("ok: %s (%d files, %d mutants in the current source)" % (s["detail"], s["files"], s["population"]))


def case_mutation_resume():
    """A stopped mutation run resumed (--mutation-resume, mutation.carried_kills):
    a kill by a failing test of an unchanged file is carried, with its log;
    a kill by timeout, a kill in a file changed since, a kill by a test no
    longer in the suite, a mutant whose text changed, and a survivor are
    judged again. The negative controls: each of those, offered as a kill,
    is refused."""
    tmp = tempfile.mkdtemp(prefix="octoguard-resume-")
    try:
        old = os.path.join(tmp, "old")
        os.makedirs(os.path.join(old, "mutation", "logs"))
        hashes = {"src/io/a.cpp": "1" * 64, "src/io/b.cpp": "2" * 64}
        base = {"file": "src/io/a.cpp", "column": 3, "operator": "cmp", "from": "<", "to": "<=", "source": "x < y"}
        chosen = [dict(base, id="a:%d" % k, line=k) for k in range(1, 7)] + [dict(base, id="b:1", line=1, file="src/io/b.cpp")]
        rows, logs = [], {}
        def row(i, status, killer, how, **kw):
            m = dict(next(c for c in chosen if c["id"] == i), **kw)
            log = "logs/%s.log" % i.replace(":", "_")
            logs[log] = " 1/3 Test  #7: %s ...........   %s    0.10 sec\n" % (killer, how)
            rows.append(dict(m, status=status, killed_by=killer, seconds=0.1, engine="schemata", log=log))
        row("a:1", "killed", "unit:kills", "***Failed")              # carried
        row("a:2", "killed", "unit:kills", "***Timeout")             # a timeout: again
        row("a:3", "survived", "", "Passed")                         # a survivor: again
        row("a:4", "killed", "unit:gone", "***Failed")               # its killer left the suite: again
        row("a:5", "killed", "unit:kills", "***Failed", source="x < z")  # its text changed: again
        row("b:1", "killed", "unit:kills", "***Exception: SegFault")  # its file changed since: again
        for log, text in logs.items():
            with open(os.path.join(old, "mutation", log), "w") as f:
                f.write(text)
        with open(os.path.join(old, "mutation", "progress.jsonl"), "w") as f:
            f.writelines(json.dumps(r) + "\n" for r in rows)
        with open(os.path.join(old, "mutation", "run.json"), "w") as f:
            json.dump({"commit": "c0ffee", "file_sha256": dict(hashes, **{"src/io/b.cpp": "3" * 64})}, f)
        logdir = os.path.join(tmp, "new", "mutation", "logs")
        os.makedirs(logdir)
        got = mutation.carried_kills([old], chosen, {"unit:kills": 7}, hashes, logdir)
        if sorted(got) != ["a:1"]:
            fail("carried %s, expected only a:1 (the others must be judged again)" % sorted(got))
        c = got["a:1"]
        if c["carried_from"]["commit"] != "c0ffee" or not os.path.isfile(os.path.join(tmp, "new", "mutation", c["log"])):
            fail("the carried kill does not name its run or lost its log: %s" % c)
        # The negative controls: the run.json that matches b.cpp carries b:1, a
        # suite that still has unit:gone carries a:4: the checks are what refuse them.
        with open(os.path.join(old, "mutation", "run.json"), "w") as f:
            json.dump({"commit": "c0ffee", "file_sha256": hashes}, f)
        got = mutation.carried_kills([old], chosen, {"unit:kills": 7, "unit:gone": 8}, hashes, logdir)
        if sorted(got) != ["a:1", "a:4", "b:1"]:
            fail("the negative controls carried %s, expected a:1, a:4 and b:1" % sorted(got))
        try:
            mutation.carried_kills([os.path.join(tmp, "none")], chosen, {}, hashes, logdir)
            fail("a directory with no stopped run was resumed")
        except ValueError:
            pass
        # The same run kept with the source (--keep-stopped): the same rules,
        # read from the file alone, with the old directory gone.
        kept = mutation.keep_stopped([old])
        if sorted(k["id"] for k in kept["parts"][0]["kills"]) != ["a:1", "a:4", "a:5", "b:1"]:
            fail("kept %s, expected the kills by a failing test (a:1, a:4, a:5, b:1)" % kept["parts"][0]["kills"])
        path = os.path.join(tmp, "kept.json")
        with open(path, "w") as f:
            f.write(mutation.stopped_text(kept))
        with open(path) as f:
            if json.load(f) != kept:
                fail("the kept file does not read back as what was kept")
        shutil.rmtree(old)
        for numbers, sha_b, want in (({"unit:kills": 7}, "2" * 64, ["a:1", "b:1"]),
                                     ({"unit:kills": 7, "unit:gone": 8}, "2" * 64, ["a:1", "a:4", "b:1"]),
                                     ({"unit:kills": 7}, "3" * 64, ["a:1"])):
            got = mutation.carried_kills([path], chosen, numbers, dict(hashes, **{"src/io/b.cpp": sha_b}), logdir)
            if sorted(got) != want:
                fail("from the kept file carried %s, expected %s" % (sorted(got), want))
        with open(os.path.join(tmp, "new", "mutation", got["a:1"]["log"])) as f:
            if "Test  #7: unit:kills" not in f.read():
                fail("the kill carried from the kept file lost its failing line")
        with open(path, "w") as f:
            json.dump({"format": "something else", "parts": []}, f)
        try:
            mutation.carried_kills([path], chosen, {}, hashes, logdir)
            fail("a file of another format was resumed")
        except ValueError:
            pass
    finally:
        shutil.rmtree(tmp)
    print("ok: a failing test's kill of an unchanged file is carried, from the run's directory or from the file kept with "
          "the source; timeouts, survivors, changed files and texts, and killers gone from the suite are judged again")


CASES = {"mutation-resume": case_mutation_resume, "mutation-record": case_mutation_record, "mutation-record-current": case_mutation_record_current, "another-python-first": case_another_python_first, "mutants-apply": case_mutants_apply, "equivalents-current": case_equivalents_current, "mutation-test-numbers": case_mutation_test_numbers, "mutation-schemata": case_mutation_schemata, "mutation-selection": case_mutation_selection, "orphaned": case_orphaned, "failing-property": case_failing_property, "unknown-id": case_unknown_id,
         "failing-test": case_failing_test, "stage-error": case_stage_error,
         "negative-not-falsified": case_negative_not_falsified, "verify": case_verify_tampering, "merge": case_merge,
         "browser": case_browser, "safety-trace": case_safety_trace, "case-structure": case_case_structure,
         "case-inherited": case_case_inherited, "case-browser": case_case_browser,
         "techniques": case_techniques, "outdated": case_outdated, "diff": case_diff, "import-circle": case_import_circle}

if __name__ == "__main__":
    if len(sys.argv) not in (2, 3) or sys.argv[1] not in CASES:
        print("usage: evidence_test.py %s" % "|".join(CASES))
        sys.exit(2)
    CASES[sys.argv[1]]()
