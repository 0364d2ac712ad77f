#!/usr/bin/python3
"""The qualification suite of the evidence tools (ctest qualification:*).

    tests/qualification.py CASE [BUILD_DIR]

Each case of the bundle tool's operational requirements (docs/tools.toml,
[[operational_requirement]]) runs twice: against the tool as it is, where it
must show the expected result, and against a copy of the tool broken on
purpose (one function replaced), where the same case must fail. A case that
passed against the broken tool would show nothing. The records case checks
every tool record against the manifest's tools and the tests; the known-
problems case checks the code's exposure against the records, and that the
scan finds each construct planted in a copy."""
import copy
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, ".."))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import evidence_test as et  # noqa: E402
from evidence_lib import bundle, gsn, mutation_record, safety, stages, techniques, tools  # noqa: E402
from evidence_lib import requirements as rq  # noqa: E402

DATA = tools.load()


def fail(msg):
    print("qualification FAILED: " + msg)
    sys.exit(1)


class Broken:
    """Replaces obj.name by repl while in the with-block."""

    def __init__(self, obj, name, repl):
        self.obj, self.name, self.repl = obj, name, repl

    def __enter__(self):
        self.saved = getattr(self.obj, self.name)
        setattr(self.obj, self.name, self.repl)

    def __exit__(self, *exc):
        setattr(self.obj, self.name, self.saved)


def tor(case):
    return next(t for t in DATA["operational_requirement"] if t["case"] == "qualification:" + case)


def run(case, check, breakage):
    """check() -> (shown, detail): the expected result was shown. It must be
    shown by the tool, and not by the tool broken by `breakage`."""
    t = tor(case)
    shown, detail = check()
    if not shown:
        fail("%s (%s): the tool does not show the expected result (%s): %s" % (t["id"], t["text"], t["expected"], detail))
    with breakage:
        shown_broken, detail_broken = check()
    if shown_broken:
        fail("%s: the case still passes against the broken tool: it could not show a defect (%s)" % (t["id"], detail_broken))
    print("ok: %s %s expected %r: %s; against the broken tool the case fails: %s"
          % (t["id"], t["text"], t["expected"], detail, detail_broken))


def failing_test():
    ev = et.synthetic()
    name = ev["tests"]["cases"][5]["name"]
    ev["tests"]["cases"][5]["status"] = "fail"
    ev["tests"] = bundle.summarize_tests(ev["tests"]["cases"])

    def check():
        e = copy.deepcopy(ev)
        v = bundle.verdict(e, et.REQ)
        return (not v["pass"] and any(name in r for r in v["reasons"])), "verdict %s" % ("PASS" if v["pass"] else "FAIL")

    real = bundle.verdict

    def misread(e, reqdata, *a, **k):  # the broken tool reads a failed status as passed
        for c in e.get("tests", {}).get("cases", []):
            if c["status"] == "fail":
                c["status"] = "pass"
        return real(e, reqdata, *a, **k)
    run("failing-test-fails-the-verdict", check, Broken(bundle, "verdict", misread))


def orphaned():
    target = next(r for r in et.REQ["requirement"] if r["id"] == "REQ-IDX-6")
    ev = et.synthetic()
    pats = [rq.pattern(t) for t in target["tests"]]
    ev["tests"] = bundle.summarize_tests([c for c in ev["tests"]["cases"] if not any(p.match(c["name"]) for p in pats)])

    def check():
        e = copy.deepcopy(ev)
        v = bundle.verdict(e, et.REQ)
        r = next(x for x in e["requirements"] if x["id"] == "REQ-IDX-6")
        return (r["verdict"] == "orphaned" and not v["pass"]), "REQ-IDX-6 %s, verdict %s" % (
            r["verdict"], "PASS" if v["pass"] else "FAIL")

    real = bundle.judge_requirement

    def no_missing(req, e):
        j = real(req, e)
        j["items"] = [dict(i, status="pass") for i in j["items"]]
        j["verdict"] = "pass"
        return j
    run("orphaned-requirement-fails", check, Broken(bundle, "judge_requirement", no_missing))


def changed_byte():
    ev = et.positive_control()

    def check():  # seal, change one byte, verify: all with the tool under test
        d = tempfile.mkdtemp()
        try:
            et.write_bundle(ev, d)
            with open(os.path.join(d, "artefact.txt"), "r+b") as f:
                b = f.read(1)
                f.seek(0)
                f.write(bytes([b[0] ^ 1]))
            p = bundle.verify(d, et.REQ)
            return any("artefact.txt" in x and "SHA-256" in x for x in p), "; ".join(p) or "verifies"
        finally:
            shutil.rmtree(d)
    # The broken tool hashes a file's size, not its bytes.
    run("changed-byte-fails-verify", check, Broken(bundle, "sha256", lambda path: "%064x" % os.path.getsize(path)))


def dangling():
    real = gsn.build

    def planted(*a, **k):
        n = real(*a, **k)
        n["G_SG-4"]["supportedBy"].append("G_planted")
        return n

    def check():
        with Broken(gsn, "build", planted):
            e = et.synthetic()
            v = bundle.verdict(e, et.REQ)
        return (not v["pass"] and any("G_planted" in r for r in v["reasons"])), "verdict %s" % (
            "PASS" if v["pass"] else "FAIL")
    run("dangling-case-link-fails", check, Broken(gsn, "check", lambda nodes: []))


def stale_mutation_record():
    root = tempfile.mkdtemp()
    try:
        f = "src/io/a.cpp"
        os.makedirs(os.path.join(root, "src", "io"))
        with open(os.path.join(root, f), "w") as fh:
            fh.write("int a;\n")
        judged_sha = mutation_record._sha(os.path.join(root, f))
        rec = {"name": "run", "commit": "c" * 40, "made": "x", "sources": {f: judged_sha}, "rejudged": [],
               "mutants": [{"id": "%s:1:%d:cmp" % (f, k), "status": "killed", "killed_by": "t"} for k in range(20)]}
        ms = [{"id": m["id"], "file": f} for m in rec["mutants"]]
        with open(os.path.join(root, f), "a") as fh:
            fh.write("int b;\n")  # changed after the run

        def check():
            s = mutation_record.judge([rec], root=root, mutants=ms, eq={})
            e = et.synthetic()
            e["mutation_records"] = {gsn.MUTATION_SCOPE: s}
            v = bundle.verdict(e, et.REQ)
            shown = s["status"] == "stale" and s["stale_files"] == [f] and not v["pass"] and \
                any("Sn_mutation_io" in r for r in v["reasons"])
            return shown, "record %s (%s), verdict %s" % (s["status"], s["detail"], "PASS" if v["pass"] else "FAIL")
        # The broken tool hashes the file as it was judged, whatever it holds now.
        run("changed-source-stales-mutation-record", check, Broken(mutation_record, "_sha", lambda path: judged_sha))
    finally:
        shutil.rmtree(root)


def outdated():
    changed = copy.deepcopy(et.REQ)
    changed["requirement"][0]["text"] += " (changed)"
    rid = changed["requirement"][0]["id"]
    sdata = safety.load()

    def check():  # reviewed, then changed, then judged: all with the tool under test
        reviewed = {r["id"]: safety.fingerprint(r, sdata) for r in et.REQ["requirement"]}
        e = et.synthetic()
        v = bundle.verdict(e, changed, sdata, reviewed=reviewed)
        r = next(x for x in e["requirements"] if x["id"] == rid)
        return (r["verdict"] == "outdated" and not v["pass"]), "%s %s, verdict %s" % (
            rid, r["verdict"], "PASS" if v["pass"] else "FAIL")
    real = safety.fingerprint
    # The broken tool's fingerprint leaves the requirement's text out.
    run("changed-requirement-is-outdated", check,
        Broken(safety, "fingerprint", lambda req, sd: real(dict(req, text=""), sd)))


def unjustified():
    tdata = techniques.load()
    cut = copy.deepcopy(tdata)
    next(r for r in cut["technique"] if r["table"] == "B.9" and r["ref"] == "1").pop("justification")

    def check():
        e = et.synthetic()
        v = bundle.verdict(e, et.REQ, tdata=cut)
        return (not v["pass"] and any("B.9 1" in r for r in v["reasons"])), "verdict %s" % (
            "PASS" if v["pass"] else "FAIL")
    real = techniques.judge

    def lenient(ev, td, target=None):
        m = real(ev, td, target)
        m["open"] = []
        return m
    run("unjustified-technique-fails", check, Broken(techniques, "judge", lenient))


def records():
    build = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build", "release")
    p = subprocess.run(["ctest", "--test-dir", build, "-N"], capture_output=True, text=True)
    names = [l.split(": ", 1)[1].strip() for l in p.stdout.splitlines() if l.strip().startswith("Test") and ": " in l]
    if not names:
        fail("ctest -N in %s listed no test" % build)
    keys = list(stages.tool_versions().keys())
    problems = tools.check_records(DATA, keys, names)
    if problems:
        fail("the tool records have gaps: %s" % "; ".join(problems))
    # Negative controls: a record without its cross-check, a manifest tool without a record.
    cut = copy.deepcopy(DATA)
    cut["tool"][0].pop("cross_check")
    extra = tools.check_records(cut, keys + ["a tool nobody recorded"], names)
    if not any("has no cross_check" in x for x in extra) or not any("a tool nobody recorded" in x for x in extra):
        fail("a planted gap in the records was not caught: %s" % extra)
    print("ok: %d tool records cover the manifest's %d tools, every noticed_by matches a test, %d operational "
          "requirements name their cases; planted gaps caught: %s" % (
              len(DATA["tool"]), len(keys), len(DATA["operational_requirement"]), "; ".join(extra)))


def known_problems():
    found = tools.scan()
    problems = tools.check_known_problems(DATA, found)
    if problems:
        fail("; ".join(problems))
    planted = ("bool Ready(int x);\nbool done = false;\nint f(bool a, bool b, int x) {\n"
               "  if (a && true) return 1;\n  if (done != a) return 2;\n  if (!a || b) return 3;\n  if (x) return 4;\n"
               "  return 0;\n}\n")
    got = tools.scan_text(tools.strip(planted), tools._bool_names([planted]), "planted.cpp")
    missed = [c for c in tools.CONSTRUCTS if not got[c]]
    if missed:
        fail("the scan missed a planted %s" % ", ".join(missed))
    clean = tools.scan_text(tools.strip("int g(int x) { // a && true\n  return x > 1 && x < 3 ? 1 : 0;\n}\n"),
                            set(), "clean.cpp")
    if clean["constant_condition"] or clean["bool_equality"]:
        fail("the scan reported constructs in a comment or a comparison of numbers: %s" % clean)
    flipped = copy.deepcopy(DATA)
    flipped["known_problem"][0]["exposed"] = not flipped["known_problem"][0]["exposed"]
    if not tools.check_known_problems(flipped, found):
        fail("a known problem whose exposure is recorded wrongly was not caught")
    print("ok: %s; a planted line of each construct is found (%s); comments and comparisons of numbers are not; "
          "a wrongly recorded exposure is caught: %s" % (
              ", ".join("%s %s (%d lines)" % (kp["id"], "exposed" if kp["exposed"] else "not exposed",
                                             len(found[kp["construct"]])) for kp in DATA["known_problem"]),
              ", ".join("%s at %s" % (c, got[c][0]) for c in tools.CONSTRUCTS),
              tools.check_known_problems(flipped, found)[0][:100]))


CASES = {"failing-test-fails-the-verdict": failing_test, "orphaned-requirement-fails": orphaned,
         "changed-byte-fails-verify": changed_byte, "dangling-case-link-fails": dangling,
         "changed-requirement-is-outdated": outdated, "unjustified-technique-fails": unjustified,
         "tool-records": records, "known-problems": known_problems,
         "changed-source-stales-mutation-record": stale_mutation_record}

if __name__ == "__main__":
    if len(sys.argv) not in (2, 3) or sys.argv[1] not in CASES:
        print("usage: qualification.py %s [BUILD_DIR]" % "|".join(CASES))
        sys.exit(2)
    CASES[sys.argv[1]]()
