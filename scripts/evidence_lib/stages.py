"""The stages of scripts/evidence.py: each builds what it needs, runs, copies
its artefacts into the bundle and returns its part of evidence.json. A stage
that cannot run (a missing tool, a build that fails, a crash) raises
StageError: the stage is recorded as an error and the verdict fails."""
import concurrent.futures
import glob
import json
import os
import platform
import re
import shutil
import subprocess
import time

import junitparser

from . import bundle
from . import mutation
from . import requirements as rq

ROOT = rq.ROOT
PY = "/usr/bin/python3"


class StageError(Exception):
    pass


class Runner:
    """Runs commands, keeps each one's output in the bundle's logs/ and the
    command line in the manifest."""

    def __init__(self, out, verbose=True):
        self.out = out
        self.commands = []
        self.verbose = verbose
        os.makedirs(os.path.join(out, "logs"), exist_ok=True)

    def run(self, cmd, log, cwd=ROOT, env=None, check=True, timeout=None):
        t0 = time.time()
        path = os.path.join(self.out, "logs", log)
        with open(path, "w", encoding="utf-8", errors="replace") as f:
            try:
                p = subprocess.run(cmd, cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT, text=True, timeout=timeout)
                rc = p.returncode
            except subprocess.TimeoutExpired:
                rc = "timeout"
            except OSError as e:
                f.write("cannot start: %s\n" % e)
                rc = "cannot start"
        dt = time.time() - t0
        self.commands.append({"cmd": " ".join(cmd), "cwd": os.path.relpath(cwd, ROOT) if cwd.startswith(ROOT) else cwd,
                              "exit": rc, "seconds": round(dt, 2), "log": "logs/" + log})
        if check and rc != 0:
            raise StageError("%s exited %s (logs/%s)" % (" ".join(cmd[:3]), rc, log))
        return rc

    def log_text(self, log):
        with open(os.path.join(self.out, "logs", log), encoding="utf-8", errors="replace") as f:
            return f.read()


def need(tool):
    p = shutil.which(tool)
    if not p:
        raise StageError("%s not found (scripts/setup.sh installs it)" % tool)
    return p


def version(cmd):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        return (p.stdout or p.stderr).strip().splitlines()[0]
    except (OSError, IndexError, subprocess.TimeoutExpired):
        return "not found"


def dpkg_version(pkg):
    try:
        p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg], capture_output=True, text=True)
        return p.stdout.strip() if p.returncode == 0 else "not installed"
    except OSError:
        return "unknown"


# --- manifest ----------------------------------------------------------------

def git(*args):
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True).stdout.strip()


def commit_info():
    c = git("rev-parse", "HEAD") or "unknown"
    dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    return c, dirty


def machine():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = 0
    try:
        with open("/proc/meminfo") as f:
            mem = int(f.readline().split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    osname = platform.platform()
    try:
        with open("/etc/os-release") as f:
            for line in f:
                if line.startswith("PRETTY_NAME="):
                    osname = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    return {"hostname": platform.node(), "cpu": cpu, "cores": os.cpu_count() or 0, "memory_bytes": mem,
            "os": osname, "kernel": platform.release()}


def tool_versions():
    v = {
        "g++": version(["g++", "--version"]), "clang++ (libFuzzer)": version(["clang++", "--version"]),
        "clang++-19 (MC/DC)": version(["clang++-19", "--version"]), "llvm-cov-19": version(["llvm-cov-19", "--version"]),
        "cmake": version(["cmake", "--version"]), "ninja": version(["ninja", "--version"]),
        "ctest": version(["ctest", "--version"]), "z3": version(["z3", "--version"]), "cvc5": version(["cvc5", "--version"]),
        "gcovr": version(["gcovr", "--version"]), "python3": version([PY, "--version"]),
        "chromium": version(["chromium", "--version"]), "dot": version(["dot", "-V"]),
    }
    for pkg in ("libeigen3-dev", "libcgal-dev", "libgmp-dev", "libmpfr-dev", "librapidcheck-dev", "catch2",
                "nlohmann-json3-dev", "libcli11-dev", "libfcl-dev", "libbullet-dev", "libbenchmark-dev", "libz3-dev", "cvc5",
                "libclang-rt-14-dev", "clang-19", "llvm-19", "python3-jsonschema", "python3-junitparser", "python3-jinja2",
                "python3-yaml", "graphviz"):
        v["deb:" + pkg] = dpkg_version(pkg)
    return v


def build_flags():
    """Compilers and flags of every build tree the bundle used."""
    out = {}
    for tree in ("release", "coverage", "fuzz"):
        cache = os.path.join(ROOT, "build", tree, "CMakeCache.txt")
        if not os.path.exists(cache):
            continue
        keep = {}
        with open(cache, encoding="utf-8", errors="replace") as f:
            for line in f:
                m = re.match(r"^(CMAKE_CXX_COMPILER|CMAKE_BUILD_TYPE|CMAKE_CXX_FLAGS[A-Z_]*|OCTOGUARD_[A-Z_]+):[A-Z]+=(.*)$", line)
                if m:
                    keep[m.group(1)] = m.group(2)
        out[tree] = keep
    return out


# --- builds ------------------------------------------------------------------

def build(r, preset, targets=None, log=None, extra=()):
    r.run(["cmake", "--preset", preset, *extra], "configure-%s.log" % preset)
    cmd = ["cmake", "--build", "--preset", preset]
    if targets:
        cmd += ["--target", *targets]
    r.run(cmd, log or "build-%s.log" % preset)


# --- stage: tests ------------------------------------------------------------

def parse_junit(path):
    cases = []
    xml = junitparser.JUnitXml.fromfile(path)
    suites = [xml] if isinstance(xml, junitparser.TestSuite) else list(xml)
    for s in suites:
        for c in s:
            status = "pass"
            for res in c.result:
                if isinstance(res, (junitparser.Failure, junitparser.Error)):
                    status = "fail"
                elif isinstance(res, junitparser.Skipped) and status != "fail":
                    status = "skip"
            cases.append({"name": c.name, "status": status, "seconds": round(float(c.time or 0.0), 3)})
    return cases


EXHAUSTIVE_COUNTS = re.compile(
    r"exhaustive: (\d+) worlds x (\d+) configurations = (\d+) runs, (\d+) distinct octree states, (\d+) moves within "
    r"the bound and (\d+) at or beyond it \((\d+) steps")


def exhaustive_counts(junit):
    """The counts the bounded exhaustive check printed (proofs/README.md), from
    the test output the JUnit file keeps: the quick bound, and whether the
    planted bug was caught and where."""
    out = {}
    xml = junitparser.JUnitXml.fromfile(junit)
    suites = [xml] if isinstance(xml, junitparser.TestSuite) else list(xml)
    for s in suites:
        for c in s:
            if not c.name.startswith("exhaustive:"):
                continue
            text = c.system_out or ""
            m = EXHAUSTIVE_COUNTS.search(text)
            entry = {"test": c.name, "passed": not any(isinstance(x, (junitparser.Failure, junitparser.Error)) for x in c.result)}
            if m:
                keys = ("worlds", "configurations", "runs", "states", "moves_within", "moves_beyond", "steps")
                entry.update({k: int(v) for k, v in zip(keys, m.groups())})
            f = re.search(r"exhaustive: FAILED: (.*)", text)
            if f:
                entry["first_failure"] = f.group(1).strip()
            out[c.name.split(":", 1)[1]] = entry
    return out


def stage_tests(r, prof):
    need("ctest")
    build(r, "release")
    os.makedirs(os.path.join(r.out, "tests"), exist_ok=True)
    junit = os.path.join(r.out, "tests", "junit.xml")
    rc = r.run(["ctest", "--preset", "release", "--output-junit", junit, "--timeout", "600"], "ctest.log", check=False)
    if not os.path.exists(junit):
        raise StageError("ctest wrote no JUnit file (exit %s, logs/ctest.log)" % rc)
    cases = parse_junit(junit)
    if not cases:
        raise StageError("the JUnit file names no test")
    res = bundle.summarize_tests(cases)
    res["ctest_exit"] = rc if isinstance(rc, int) else -1
    res["junit"] = "tests/junit.xml"
    res["exhaustive"] = exhaustive_counts(junit)
    if rc != 0 and res["failed"] == 0:
        raise StageError("ctest exited %s but no test is marked failed (logs/ctest.log)" % rc)
    return res


# --- stage: property campaigns and negative controls -------------------------

def parse_negatives(text):
    out = []
    name = None
    for line in text.splitlines():
        m = re.match(r"^- (negative .+)$", line)
        if m:
            name = m.group(1)
            continue
        if name is None:
            continue
        m = re.match(r"^Falsifiable after (\d+) tests?(?: and (\d+) shrinks?)?", line)
        if m:
            out.append({"name": name, "falsified": True, "after_cases": int(m.group(1)),
                        "shrinks": int(m.group(2) or 0)})
            name = None
            continue
        m = re.match(r"^OK, passed (\d+) tests", line)
        if m:
            out.append({"name": name, "falsified": False, "after_cases": int(m.group(1)), "shrinks": 0})
            name = None
    return out


def parse_hypothesis_negatives(text):
    """The lines "negative control NAME: falsified after N examples" that
    tests/python/test_properties.py prints."""
    out = []
    for line in text.splitlines():
        m = re.match(r"^negative control (.+): (falsified|NOT falsified) after (\d+) examples?$", line.strip())
        if m:
            out.append({"name": "negative " + m.group(1), "falsified": m.group(2) == "falsified",
                        "after_cases": int(m.group(3)), "shrinks": 0})
    return out


def stage_properties(r, prof, seed):
    build(r, "release", ["octoguard_properties", "octoguard_oracle_properties", "octoguard_python", "octoguard_cli"],
          "build-properties.log")
    pdir = os.path.join(r.out, "properties")
    os.makedirs(pdir, exist_ok=True)
    cjson = os.path.join(pdir, "campaign.json")
    r.run([PY, os.path.join(ROOT, "scripts", "campaign.py"), "--no-build", "--minutes", str(prof["campaign_minutes"]),
           "--seed", str(seed * 1000), "--batch", str(prof["campaign_batch"]), "--json", cjson,
           "--out-dir", os.path.join(pdir, "campaign")], "campaign.log", check=False)
    if not os.path.exists(cjson):
        raise StageError("the campaign wrote no result (logs/campaign.log): killed or crashed")
    with open(cjson, encoding="utf-8") as f:
        camp = json.load(f)
    if not camp.get("complete"):
        raise StageError("the campaign did not finish (logs/campaign.log)")
    negs = []
    for exe, cases in (("octoguard_properties", 300), ("octoguard_oracle_properties", 100)):
        log = "negative-%s.log" % exe
        env = dict(os.environ, RC_PARAMS="seed=%d max_success=%d" % (seed, cases),
                   OCTOGUARD_CASE_DIR=os.path.join(pdir, "negative-cases"))
        rc = r.run([os.path.join(ROOT, "build", "release", "properties", exe), "[negative]"], log, env=env, check=False)
        found = parse_negatives(r.log_text(log))
        if not found:
            raise StageError("%s [negative] reported no negative control (exit %s, logs/%s)" % (exe, rc, log))
        for n in found:
            n["executable"] = exe
            n["log"] = "logs/" + log
        negs += found
    # The Hypothesis properties' negative controls (tests/python/test_properties.py).
    log = "negative-hypothesis.log"
    env = dict(os.environ, PYTHONPATH=os.path.join(ROOT, "build", "release", "python"),
               OCTOGUARD=os.path.join(ROOT, "build", "release", "src", "cli", "octoguard"))
    rc = r.run([PY, "-m", "pytest", "-q", "-s", "-p", "no:cacheprovider",
                os.path.join(ROOT, "tests", "python", "test_properties.py"), "-k", "negative"], log, env=env, check=False)
    found = parse_hypothesis_negatives(r.log_text(log))
    if not found:
        raise StageError("the Hypothesis negative controls reported nothing (exit %s, logs/%s)" % (rc, log))
    for n in found:
        n["executable"] = "hypothesis"
        n["log"] = "logs/" + log
    negs += found
    res = {"seeds": camp["seeds"], "minutes": camp["minutes"], "batch": camp["batch"], "rounds": camp["rounds"],
           "properties": camp["properties"], "negative_controls": negs, "progress": camp.get("progress", []),
           "case_files": camp.get("case_files", [])}
    if camp.get("unattributed_failures"):
        res["_problem"] = "the campaign failed outside a property: %s" % camp["unattributed_failures"]
    return res


# --- stage: fuzzing ----------------------------------------------------------

FUZZ_TARGETS = ("geometry", "scene_json", "trace_csv", "waypoints", "case_file", "index_ops", "monitor_motion", "urdf")
FUZZ_DICT = {"scene_json": "json.dict", "case_file": "json.dict", "trace_csv": "csv.dict", "waypoints": "csv.dict", "urdf": "urdf.dict"}


def parse_libfuzzer(text):
    res = {"executions": 0, "exec_per_s": 0.0, "coverage": 0, "features": 0, "corpus": 0, "new_units": 0, "peak_rss_mb": 0}
    for line in text.splitlines():
        m = re.match(r"^stat::(\w+):\s+(\d+)", line)
        if m:
            k, v = m.group(1), int(m.group(2))
            if k == "number_of_executed_units":
                res["executions"] = v
            elif k == "average_exec_per_sec":
                res["exec_per_s"] = float(v)
            elif k == "new_units_added":
                res["new_units"] = v
            elif k == "peak_rss_mb":
                res["peak_rss_mb"] = v
        m = re.match(r"^#\d+\s+\w+\s+cov: (\d+) ft: (\d+) corp: (\d+)", line)
        if m:
            res["coverage"], res["features"], res["corpus"] = int(m.group(1)), int(m.group(2)), int(m.group(3))
    return res


def stage_fuzz(r, prof, seed):
    need("clang++")
    build(r, "fuzz", ["octoguard_fuzz_%s" % t for t in FUZZ_TARGETS], "build-fuzz.log")
    fdir = os.path.join(r.out, "fuzz")
    os.makedirs(fdir, exist_ok=True)
    # One campaign per core at a time: each libFuzzer process is single-threaded
    # and runs for a fixed time, so two cores halve the stage's wall time
    # without changing any campaign's budget.
    jobs = max(1, min(prof.get("fuzz_jobs") or (os.cpu_count() or 1), len(FUZZ_TARGETS)))

    def campaign(t):
        work = os.path.join(ROOT, "build", "evidence-fuzz", "%s-%d" % (t, seed))
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
        # The quick profile starts from an evenly spread subset of the seed
        # corpus: under ASan index_ops runs 4 inputs a second, and its whole
        # corpus (replayed by ctest's fuzz:index_ops:replay anyway) would
        # spend the budget before the first mutation.
        seeds = sorted(os.listdir(os.path.join(ROOT, "fuzz", "corpus", t)))
        limit = prof.get("fuzz_seed_inputs") or len(seeds)
        step = max(1, -(-len(seeds) // limit))
        used = seeds[::step]
        for n in used:
            shutil.copy(os.path.join(ROOT, "fuzz", "corpus", t, n), work)
        crash = os.path.join(fdir, "finding-%s-" % t)
        cmd = [os.path.join(ROOT, "build", "fuzz", "fuzz", "octoguard_fuzz_" + t), "-seed=%d" % seed,
               "-max_total_time=%d" % prof["fuzz_seconds"], "-print_final_stats=1", "-timeout=10", "-rss_limit_mb=2048",
               "-artifact_prefix=" + crash, work]
        if t in FUZZ_DICT:
            cmd.insert(1, "-dict=" + os.path.join(ROOT, "fuzz", "dict", FUZZ_DICT[t]))
        log = "fuzz-%s.log" % t
        t0 = time.time()
        rc = r.run(cmd, log, check=False, timeout=prof["fuzz_seconds"] + 300)
        res = parse_libfuzzer(r.log_text(log))
        res["seconds"] = round(time.time() - t0, 1)
        res["seed_corpus"] = len(seeds)
        res["seed_inputs_used"] = len(used)
        res["findings"] = sorted(os.path.basename(p) for p in glob.glob(crash + "*"))
        res["log"] = "logs/" + log
        if res["findings"]:
            res["status"], res["message"] = "fail", "finding(s) kept in fuzz/"
        elif rc != 0 or res["executions"] == 0:
            res["status"], res["message"] = "error", "libFuzzer exited %s with %d executions" % (rc, res["executions"])
        else:
            res["status"], res["message"] = "pass", ""
        return res

    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        results = list(pool.map(campaign, FUZZ_TARGETS))
    return {"targets": dict(zip(FUZZ_TARGETS, results)), "parallel_campaigns": jobs}


# --- stage: proof obligations ------------------------------------------------

def prover_of(path):
    """The prover a query file asks for: its first line "; prover: cvc5", else z3."""
    with open(path, encoding="utf-8") as f:
        first = f.readline()
    return "cvc5" if re.match(r"^;\s*prover:\s*cvc5", first) else "z3"


def stage_proofs(r, prof):
    provers = {"z3": need("z3"), "cvc5": need("cvc5")}
    args = {"z3": ["-T:120"], "cvc5": ["--incremental", "--tlimit-per=120000"]}
    obls = []
    files = [(f, "unsat") for f in sorted(glob.glob(os.path.join(ROOT, "proofs", "*.smt2")))]
    files += [(f, "sat") for f in sorted(glob.glob(os.path.join(ROOT, "proofs", "negative", "*.smt2")))]
    for f, expected in files:
        name = os.path.splitext(os.path.basename(f))[0]
        if expected == "sat":
            name = "negative:" + name
        prover = prover_of(f)
        log = "%s-%s.log" % (prover, name.replace(":", "-"))
        t0 = time.time()
        r.run([provers[prover], *args[prover], f], log, check=False)
        lines = [l.strip() for l in r.log_text(log).splitlines() if l.strip()]
        results = [l for l in lines if l in ("sat", "unsat", "unknown", "timeout")]
        # Every query of the file must give the expected answer; an error line
        # (a query that did not run) makes the file an error.
        if any(l.startswith("(error") for l in lines) or not results:
            result = "error"
        elif all(x == expected for x in results):
            result = expected
        else:
            result = next(x for x in results if x != expected)
        obls.append({"name": name, "file": os.path.relpath(f, ROOT), "prover": prover, "queries": len(results),
                     "expected": expected, "result": result, "seconds": round(time.time() - t0, 2), "log": "logs/" + log})
    if not obls:
        raise StageError("no proof obligation found under proofs/")
    return {"z3": version([provers["z3"], "--version"]), "cvc5": version([provers["cvc5"], "--version"]),
            "obligations": obls}


# --- stage: structural coverage ----------------------------------------------

CORE_FILTERS = [r"src/core/", r"src/io/", r"include/octoguard/"]
# What the coverage, MC/DC and mutation builds need for the tests they run.
SUITE_TARGETS = mutation.SUITE_TARGETS
COVERAGE_CTEST = ["-L", "unit|fuzz|property|cli|urdf|picture", "-E", "streaming-memory|reproduce"]


def instrumented_run(r):
    """The clang 19 tree of the mcdc preset (source-based coverage with MC/DC
    of the core), one run of the tests in it, and the merged profile. The
    coverage stage (line and branch) and the mcdc stage read this one run:
    whichever of them runs first builds and runs it."""
    if getattr(r, "_instrumented", None):
        return r._instrumented
    need("clang++-19")
    need("llvm-cov-19")
    prof_tool = need("llvm-profdata-19")
    bdir = os.path.join(ROOT, "build", "mcdc")
    raw = os.path.join(bdir, "profraw")
    shutil.rmtree(raw, ignore_errors=True)
    os.makedirs(raw)
    build(r, "mcdc", SUITE_TARGETS)
    env = dict(os.environ, LLVM_PROFILE_FILE=os.path.join(raw, "%p-%m.profraw"))
    r.run(["ctest", "--test-dir", bdir, "-j2", "--timeout", "900", *COVERAGE_CTEST], "ctest-mcdc.log", env=env, check=False)
    data = os.path.join(bdir, "merged.profdata")
    raws = glob.glob(os.path.join(raw, "*.profraw"))
    if not raws:
        raise StageError("the instrumented tests wrote no profile")
    # A process a test kills on purpose (a memory limit, a closed pipe) leaves
    # a truncated profile: merged without it, and counted in the result.
    r.run([prof_tool, "merge", "-sparse", "--failure-mode=all", "-o", data, *raws], "profdata.log")
    unreadable = r.log_text("profdata.log").count("invalid instrumentation profile")
    objargs = instrumented_objects(bdir)
    r._instrumented = {"data": data, "objargs": objargs, "profiles": len(raws), "unreadable": unreadable}
    return r._instrumented


# The executables the mutation runner's per-test coverage reads besides
# (the mcdc-oracle tree builds the oracle's).
PER_TEST_OBJECTS = ("tests/octoguard_urdf_tests", "fuzz/octoguard_fuzz_case_file_replay", "tests/octoguard_oracle_tests",
                    "tests/octoguard_urdf_oracle_tests", "properties/octoguard_oracle_properties")


def instrumented_objects(bdir, extra=()):
    """llvm-cov's object arguments: every instrumented executable of the mcdc
    tree (and those of `extra` that exist)."""
    objs = []
    for exe in ("tests/octoguard_unit_tests", "tests/octoguard_alloc_tests", "properties/octoguard_properties",
                "src/cli/octoguard", *("fuzz/octoguard_fuzz_%s_replay" % t for t in FUZZ_TARGETS if t != "case_file"), *extra):
        p = os.path.join(bdir, exe)
        if os.path.exists(p):
            objs.append(p)
    if not objs:
        raise StageError("the mcdc build made none of the instrumented executables")
    return [objs[0]] + [a for o in objs[1:] for a in ("-object", o)]


def llvm_export(r, run, fmt, name):
    """llvm-cov-19 export FMT of the instrumented run, the core only, into
    coverage/NAME. Returns the file's path."""
    cov = need("llvm-cov-19")
    cdir = os.path.join(r.out, "coverage")
    os.makedirs(cdir, exist_ok=True)
    path = os.path.join(cdir, name)
    t0 = time.time()
    with open(path, "w") as f:
        p = subprocess.run([cov, "export", fmt, "-instr-profile", run["data"], *run["objargs"], *core_ignore()],
                           stdout=f, stderr=subprocess.PIPE, text=True)
    r.commands.append({"cmd": "llvm-cov-19 export %s -instr-profile merged.profdata <the instrumented executables>"
                       " -ignore-filename-regex <all but the core>" % fmt, "exit": p.returncode,
                       "seconds": round(time.time() - t0, 2)})
    if p.returncode != 0:
        raise StageError("llvm-cov export %s failed: %s" % (fmt, p.stderr.strip()[:300]))
    return path


def llvm_summary(r, run):
    """llvm-cov-19 export -summary-only of the instrumented run (once per
    bundle): per file of the core, lines, branches and MC/DC conditions."""
    if "summary" in run:
        return run["summary"]
    summ = llvm_export(r, run, "-summary-only", "llvm-cov-summary.json")
    with open(summ) as f:
        run["summary"] = json.load(f)
    return run["summary"]


core_ignore = mutation.core_ignore
parse_lcov = mutation.parse_lcov


def stage_coverage(r, prof):
    """Line and branch coverage of the core. Always: clang 19's source-based
    coverage (llvm-cov-19, of the same run the mcdc stage reads): a branch is
    each outcome, true and false, of each condition in the source. The full
    profile adds g++ --coverage read by gcovr, whose branches are g++'s
    object-code edges."""
    cov = need("llvm-cov-19")
    run = instrumented_run(r)
    cdir = os.path.join(r.out, "coverage")
    lcov = llvm_export(r, run, "-format=lcov", "llvm-cov.lcov")
    with open(lcov, encoding="utf-8") as f:
        parsed = parse_lcov(f.read())
    if not parsed:
        raise StageError("llvm-cov exported no source file of the core")
    # The figures are llvm-cov's own (its summary merges the instantiations
    # of a template); the lcov export gives the uncovered lines and branches.
    files = []
    tl = tlc = tb = tbc = 0
    for fs in llvm_summary(r, run)["data"][0]["files"]:
        sm = fs["summary"]
        files.append({"file": os.path.relpath(fs["filename"], ROOT), "lines": sm["lines"]["count"],
                      "lines_covered": sm["lines"]["covered"], "branches": sm["branches"]["count"],
                      "branches_covered": sm["branches"]["covered"]})
        tl, tlc = tl + sm["lines"]["count"], tlc + sm["lines"]["covered"]
        tb, tbc = tb + sm["branches"]["count"], tbc + sm["branches"]["covered"]
    files.sort(key=lambda f: f["file"])
    uncovered = []
    for fd in sorted(parsed, key=lambda x: x["file"]):
        for ln in sorted(fd["lines"]):
            if fd["lines"][ln] == 0:
                uncovered.append({"file": fd["file"], "line": ln, "kind": "line"})
        by_line = {}
        for ln, _, taken in fd["branches"]:
            by_line.setdefault(ln, []).append(taken)
        for ln in sorted(by_line):
            nt = sum(1 for t in by_line[ln] if t == 0)
            if nt and fd["lines"].get(ln, 0) > 0:
                uncovered.append({"file": fd["file"], "line": ln, "kind": "branch", "not_taken": nt, "of": len(by_line[ln])})
    with open(os.path.join(cdir, "uncovered-lines-and-branches.json"), "w") as f:
        json.dump(uncovered, f, indent=0)
    def ratio(c, t):
        return {"total": t, "covered": c, "percent": round(100.0 * c / t, 2) if t else 100.0}
    out = {"source": {"tool": version([cov, "--version"]), "measure": "clang 19 source-based coverage: a line is covered when"
                      " it ran; a branch is one outcome (true or false) of one condition of the source",
                      "line": ratio(tlc, tl), "branch": ratio(tbc, tb), "files": files,
                      "lcov": "coverage/llvm-cov.lcov", "uncovered": "coverage/uncovered-lines-and-branches.json",
                      "tests_run": " ".join(COVERAGE_CTEST)}}
    if prof.get("gcovr"):
        out["gcovr"] = gcovr_coverage(r, cdir)
    return out


def gcovr_coverage(r, cdir):
    """The full profile's second measure: g++ --coverage of the core, read by
    gcovr; its branches are the edges g++ emits, inlined Result<T> paths
    included."""
    need("gcovr")
    bdir = os.path.join(ROOT, "build", "coverage")
    for g in glob.glob(os.path.join(bdir, "**", "*.gcda"), recursive=True):
        os.remove(g)
    build(r, "coverage", SUITE_TARGETS)
    r.run(["ctest", "--test-dir", bdir, "-j2", "--timeout", "900", *COVERAGE_CTEST], "ctest-coverage.log", check=False)
    detail = os.path.join(cdir, "gcovr.json")
    summary = os.path.join(cdir, "gcovr-summary.json")
    filt = []
    for f in CORE_FILTERS:
        filt += ["--filter", os.path.join(ROOT, f)]
    r.run(["gcovr", "-j", "2", "--root", ROOT, *filt, "--exclude-unreachable-branches", "--exclude-throw-branches",
           "--json", detail, "--json-summary", summary, "--print-summary", bdir], "gcovr.log")
    with open(summary, encoding="utf-8") as f:
        s = json.load(f)
    with open(detail, encoding="utf-8") as f:
        d = json.load(f)
    files = []
    for fs in s["files"]:
        files.append({"file": fs["filename"], "lines": fs["line_total"], "lines_covered": fs["line_covered"],
                      "branches": fs["branch_total"], "branches_covered": fs["branch_covered"],
                      "functions": fs.get("function_total", 0), "functions_covered": fs.get("function_covered", 0)})
    uncovered = []
    for fd in d["files"]:
        for ln in fd["lines"]:
            if ln.get("gcovr/noncode"):
                continue
            if ln["count"] == 0:
                uncovered.append({"file": fd["file"], "line": ln["line_number"], "kind": "line"})
            else:
                nb = [b for b in ln.get("branches", []) if b["count"] == 0]
                if nb:
                    uncovered.append({"file": fd["file"], "line": ln["line_number"], "kind": "branch",
                                      "not_taken": len(nb), "of": len(ln["branches"])})
    with open(os.path.join(cdir, "gcovr-uncovered-lines-and-branches.json"), "w") as f:
        json.dump(uncovered, f, indent=0)
    return {"tool": version(["gcovr", "--version"]), "compiler": version(["g++", "--version"]),
            "measure": "g++ --coverage read by gcovr: a branch is an object-code edge g++ emits", "line": {"total": s["line_total"], "covered": s["line_covered"],
            "percent": s["line_percent"]}, "branch": {"total": s["branch_total"], "covered": s["branch_covered"],
            "percent": s["branch_percent"]}, "files": files, "uncovered": "coverage/gcovr-uncovered-lines-and-branches.json",
            "tests_run": " ".join(COVERAGE_CTEST)}


def parse_mcdc_show(text):
    """llvm-cov show --show-mcdc output: each decision, its conditions and
    which of them lack an independence pair."""
    decisions = []
    cur_file = None
    cur = None
    for line in text.splitlines():
        if line.startswith("/") and line.rstrip().endswith(":"):
            cur_file = line.rstrip()[:-1]
            continue
        m = re.search(r"MC/DC Decision Region \((\d+):(\d+)\) to \((\d+):(\d+)\)", line)
        if m:
            cur = {"file": cur_file, "line": int(m.group(1)), "column": int(m.group(2)), "conditions": 0,
                   "uncovered": [], "percent": None}
            decisions.append(cur)
            continue
        if cur is None:
            continue
        m = re.search(r"Number of Conditions: (\d+)", line)
        if m:
            cur["conditions"] = int(m.group(1))
            continue
        m = re.search(r"(C\d+)-Pair: not covered", line)
        if m:
            cur["uncovered"].append(m.group(1))
            continue
        m = re.search(r"Condition (C\d+) --> \((\d+):(\d+)\)", line)
        if m:
            cur.setdefault("where", {})[m.group(1)] = "%s:%s" % (m.group(2), m.group(3))
            continue
        m = re.search(r"MC/DC Coverage for Decision: ([\d.]+)%", line)
        if m:
            cur["percent"] = float(m.group(1))
            cur = None
    return decisions


def stage_mcdc(r, prof):
    cov = need("llvm-cov-19")
    run = instrumented_run(r)
    data, objargs, unreadable = run["data"], run["objargs"], run["unreadable"]
    ign = core_ignore()
    cdir = os.path.join(r.out, "coverage")
    s = llvm_summary(r, run)
    rc = r.run([cov, "show", "--show-mcdc", "-instr-profile", data, *objargs, *ign], "llvm-cov-show-mcdc.log", check=False)
    decisions = parse_mcdc_show(r.log_text("llvm-cov-show-mcdc.log"))
    with open(os.path.join(cdir, "mcdc-decisions.json"), "w") as f:
        json.dump(decisions, f, indent=0)
    sources = sorted(os.path.join(ROOT, f) for f in mutation.core_files())
    r.run([cov, "report", "--show-mcdc-summary", "--show-functions", "-Xdemangler=c++filt", "-instr-profile", data, *objargs, *sources],
          "llvm-cov-report-functions.log", check=False)
    files = []
    tot = {"mcdc": [0, 0], "branches": [0, 0], "lines": [0, 0]}
    for fs in s["data"][0]["files"]:
        sm = fs["summary"]
        mc = sm.get("mcdc", {"count": 0, "covered": 0})
        files.append({"file": os.path.relpath(fs["filename"], ROOT), "conditions": mc["count"], "conditions_covered": mc["covered"],
                      "branches": sm["branches"]["count"], "branches_covered": sm["branches"]["covered"],
                      "lines": sm["lines"]["count"], "lines_covered": sm["lines"]["covered"]})
        for k in tot:
            v = sm.get(k, {"count": 0, "covered": 0})
            tot[k][0] += v["count"]
            tot[k][1] += v["covered"]
    full = [d for d in decisions if d["percent"] is not None and d["percent"] >= 100.0]
    measured = [d for d in decisions if d["percent"] is not None]
    functions = parse_function_report(r.log_text("llvm-cov-report-functions.log"))
    def ratio(a):
        return {"total": a[0], "covered": a[1], "percent": round(100.0 * a[1] / a[0] if a[0] else 100.0, 2)}
    return {"tool": version([cov, "--version"]), "show_exit": rc, "conditions": ratio(tot["mcdc"]),
            "decisions": {"total": len(measured), "fully_covered": len(full),
                          "percent": round(100.0 * len(full) / len(measured), 2) if measured else 100.0},
            "clang_branch": ratio(tot["branches"]), "clang_line": ratio(tot["lines"]),
            "files": files, "functions": functions, "decision_list": "coverage/mcdc-decisions.json",
            "uncovered_conditions": sum(len(d["uncovered"]) for d in decisions),
            "profiles": run["profiles"], "profiles_unreadable": unreadable}


def parse_function_report(text):
    """llvm-cov report --show-functions: per function, the MC/DC columns."""
    out = []
    cur = None
    for line in text.splitlines():
        m = re.match(r"^File '(.+)':$", line)
        if m:
            cur = os.path.relpath(m.group(1), ROOT)
            continue
        parts = line.split()
        if cur and len(parts) >= 12 and parts[-1].endswith("%") and not line.startswith(("Name", "-", "TOTAL")):
            # Name Regions Miss Cover Lines Miss Cover Branches Miss Cover MC/DC Conditions Miss Cover
            try:
                conds, miss = int(parts[-3]), int(parts[-2])
            except ValueError:
                continue
            name = " ".join(parts[:-12]) if len(parts) > 13 else parts[0]
            out.append({"file": cur, "function": name, "conditions": conds, "conditions_missed": miss})
    return out


# --- stage: timing -----------------------------------------------------------

def parse_markdown_tables(text):
    tables = []
    heading = ""
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("#"):
            heading = line.lstrip("#").strip()
        if line.startswith("|") and i + 1 < len(lines) and re.match(r"^\|[-| :]+\|$", lines[i + 1].strip()):
            head = [c.strip() for c in line.strip().strip("|").split("|")]
            rows = []
            i += 2
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
                i += 1
            tables.append({"heading": heading, "columns": head, "rows": rows})
            continue
        i += 1
    return tables


def stage_timing(r, prof):
    build(r, "release", ["octoguard_bench"], "build-bench.log")
    tdir = os.path.join(r.out, "timing")
    os.makedirs(tdir, exist_ok=True)
    cmd = [os.path.join(ROOT, "build", "release", "bench", "octoguard_bench"), os.path.join(ROOT, "scenarios", "paper"),
           "--reps", str(prof["bench_reps"]), "--data", tdir]
    if prof["bench_quick"]:
        cmd.append("--quick")
    r.run(cmd, "bench.log", timeout=3600)
    md = os.path.join(tdir, "benchmarks.md")
    shutil.copy(os.path.join(r.out, "logs", "bench.log"), md)
    with open(md, encoding="utf-8") as f:
        tables = parse_markdown_tables(f.read())
    if not tables:
        raise StageError("the benchmark printed no table")
    keep = [t for t in tables if any(k in t["heading"] for k in ("Cycle time per strategy", "Per task", "Every link moving",
                                                                 "crowded cell", "Heap allocations", "same pairs",
                                                                 "Summary against", "work bound's predicted"))]
    # The work bound's prediction must cover every measured worst cycle
    # (proofs/work-bound.md, docs/safety-buffer.md): a row that does not
    # fails the stage.
    for t in tables:
        if "work bound's predicted" in t["heading"]:
            col = t["columns"].index("prediction >= worst")
            bad = [row[0] for row in t["rows"] if row[col] != "yes"]
            if bad:
                raise StageError("the work bound's predicted worst cycle is below the measured one: " + ", ".join(bad))
    return {"machine": machine(), "command": " ".join(cmd[0:1] + ["scenarios/paper"] + cmd[2:]), "tables": keep,
            "report": "timing/benchmarks.md"}
