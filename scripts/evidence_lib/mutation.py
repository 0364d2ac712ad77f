"""Mutation analysis of the production code (src/core, src/io, include/octoguard).

A small runner of our own (Debian packages no mutation tool for C++). It
lists mutants by operator, each a one-token change at a file, line and
column, builds each in a copy of the tree (build/mutation/tree; the work
tree is never touched), and runs the kill suite: ctest's unit, property,
fuzz-replay and cli tests, stopping at the first failure. A mutant is
killed when a test fails (the suite is stopped there), timed out when the
suite runs past its cap (three times the unmutated suite, at least 90 s),
survived when all pass, stillborn when it does not compile, equivalent when docs/mutation-equivalent.toml
argues it so (those are not run).

Operators: comparisons (< <= > >= == !=), boolean connectives (&& ||),
arithmetic (+ - * /), constants (0 -> 1, 1 -> 0, n -> n + 1, x -> 2x for
floating literals), returns (true <-> false) and dropped statements (an
expression statement replaced by a no-op)."""
import concurrent.futures
import glob
import hashlib
import json
import os
import random
import re
import select
import shutil
import subprocess
import time
import tomllib

from . import requirements as rq
from . import schemata
from .source import code_mask  # noqa: F401  (the mutation operators search code only)

ROOT = rq.ROOT
TREE = os.path.join(ROOT, "build", "mutation", "tree")
EQUIVALENT = os.path.join(ROOT, "docs", "mutation-equivalent.toml")
SUITE_TARGETS = ["octoguard_unit_tests", "octoguard_alloc_tests", "octoguard_properties", "octoguard_cli", "octoguard_urdf_tests",
                 *("octoguard_fuzz_%s_replay" % t for t in ("geometry", "scene_json", "trace_csv", "waypoints", "index_ops", "urdf"))]
# The exact oracle's tests (CGAL), in the kill suite of the full profile:
# P1 compares every distance with the exact one, so a witness search made
# worse is seen; CGAL's one translation unit costs a few minutes once, which
# the schemata runner pays once per run (the quick profile leaves it out).
# The two fuzz targets that judge with the oracle exist only with it
# (fuzz/CMakeLists.txt); left out, their replays were "Not Run" in a fresh
# tree and the unmutated kill suite failed. The oracle's properties (P1 to
# P7: the completeness properties judged by the exact oracle) were left out
# silently up to 366fad5: an executable that is not built has no tests
# discovered, so nothing failed; prepare() now refuses a tree with such a
# placeholder.
ORACLE_TARGETS = ["octoguard_oracle_tests", "octoguard_urdf_oracle_tests", "octoguard_oracle_properties",
                  "octoguard_fuzz_case_file_replay", "octoguard_fuzz_monitor_motion_replay"]
TARGETS = list(SUITE_TARGETS)  # what prepare() built: SUITE_TARGETS, and ORACLE_TARGETS with the oracle
KILL_FILTER = ["-L", "unit|property|fuzz|cli|urdf|picture", "-E", "streaming-memory|reproduce"]
RUN_OPTIONS = ["--stop-on-failure", "--timeout", "120"]
KILL_CTEST = [*KILL_FILTER, *RUN_OPTIONS]

SWAPS = [
    ("cmp", r"(?<=\s)<=(?=\s)", "<"), ("cmp", r"(?<=\s)<(?=\s)", "<="),
    ("cmp", r"(?<=\s)>=(?=\s)", ">"), ("cmp", r"(?<=\s)>(?=\s)", ">="),
    ("cmp", r"(?<=\s)==(?=\s)", "!="), ("cmp", r"(?<=\s)!=(?=\s)", "=="),
    ("bool", r"(?<=\s)&&(?=\s)", "||"), ("bool", r"(?<=\s)\|\|(?=\s)", "&&"),
    ("arith", r"(?<=\s)\+(?=\s)", "-"), ("arith", r"(?<=\s)-(?=\s)", "+"),
    ("arith", r"(?<=\s)\*(?=\s)", "/"), ("arith", r"(?<=\s)/(?=\s)", "*"),
    ("return", r"\breturn true;", "return false;"), ("return", r"\breturn false;", "return true;"),
]
NUMBER = re.compile(r"(?<![\w.])(\d+\.\d*(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+|\d+)(?![\w.])")
# The name chain: names joined by a separator, each name `\w*` (not a
# repetition of `[\w.]*` with an optional separator, which can split one
# long dotted name in exponentially many ways: a line that is no statement
# then backtracks through all of them).
STATEMENT = re.compile(r"^(\s*)([A-Za-z_]\w*(?:(?:->|\.|::)[A-Za-z_]\w*)*(?:->|\.|::)?(?:\[[^\]]*\])?\s*"
                       r"(?:\(.*\)|[-+*/|&]?=\s*[^=].*|\+\+|--));\s*$")
DECL_START = re.compile(r"^\s*(return|const|auto|static|constexpr|using|typedef|template|case|default|goto|break|continue|"
                        r"throw|delete|new|int|double|float|bool|char|unsigned|long|short|void|std::|struct|class|enum|"
                        r"namespace|if|for|while|switch|do|else)\b")


# The mutation build: -O1 to rebuild fast, and libstdc++'s bounds checks, so
# that a mutant that reads past the end of a vector, string or string_view
# (a `<` made `<=` in a loop) aborts the test that runs it instead of
# reading whatever lies beyond: found by the full run of json.cpp, where
# two such mutants survived silently.
# CGAL's own assertions are off (CGAL_NDEBUG): they check the oracle, not the
# code under mutation, and made the exact mesh test three times slower.
MUTATION_FLAGS = "-O1 -D_GLIBCXX_ASSERTIONS -DCGAL_NDEBUG"
# The schemata engine builds once per run, so it pays for -O2 once and every
# mutant's suite runs faster: the unmutated kill suite takes about 34 s at the
# release build's -O3 and 86 s at -O1 on this machine, and a survivor runs
# every test that executes its line. The assertions stay on (no NDEBUG): an
# assert that a mutant trips kills it.
SCHEMATA_FLAGS = "-O2 -D_GLIBCXX_ASSERTIONS -DCGAL_NDEBUG"

# The production code: the kernel, the file formats and the public headers.
PRODUCTION_DIRS = ("src/core", "src/io", "include/octoguard")


def core_files():
    files = sorted(os.path.relpath(os.path.join(top, n), ROOT)
                   for d in PRODUCTION_DIRS for top, _, names in os.walk(os.path.join(ROOT, d))
                   for n in names if n.endswith((".cpp", ".h")))
    return files


def _starts_statement(mlines, ln):
    """Whether masked line ln (1-based) starts a statement: the code line
    before it ends one (;, a brace, a control statement's ), a label's :, an
    else) or is a preprocessor line, or there is none."""
    for k in range(ln - 2, -1, -1):
        prev = mlines[k].split("//")[0].rstrip()
        if prev.strip():
            return prev.lstrip().startswith("#") or bool(re.search(r"[;{}):]$|\belse$", prev))
    return True


def mutants_of(rel, text=None):
    """The mutants of one file (relative to the repository), or of `text`
    named rel."""
    if text is None:
        with open(os.path.join(ROOT, rel), encoding="utf-8") as f:
            text = f.read()
    masked = code_mask(text)
    lines = text.split("\n")
    mlines = masked.split("\n")
    out = []
    for ln, (line, m) in enumerate(zip(lines, mlines), start=1):
        s = m.strip()
        if not s or s.startswith("#") or "static_assert" in m or "template" in m or "operator" in m:
            continue
        for op, rx, rep in SWAPS:
            if op == "arith" and '"' in m:  # string concatenation: a '-' would not compile
                continue
            for mt in re.finditer(rx, m):
                if op == "cmp" and mt.group(0) in "<>" and re.search(r"\w<\w|<[\w:]+>", m):
                    continue
                out.append((op, ln, mt.start(), mt.group(0), rep))
        for mt in NUMBER.finditer(m):
            tok = mt.group(0)
            if "." in tok or "e" in tok.lower():
                rep = repr(float(tok) * 2.0) if float(tok) != 0.0 else "1.0"  # 2 x 0.0 would be no change
            elif tok == "0":
                rep = "1"
            elif tok == "1":
                rep = "0"
            else:
                rep = str(int(tok) + 1)
            out.append(("const", ln, mt.start(), tok, rep))
        st = STATEMENT.match(m)
        # A statement that declares (a declaration, or a macro of the OG_TRY
        # family, which declares its first argument) is not dropped: the
        # classic runner would find it stillborn, and the schema's block
        # around it would hide the name from the lines after, failing the
        # whole file's schema (case_file.cpp's OG_CASE_TRY did).
        # Nor is a line that continues the statement of the lines above it
        # (the one before does not end one): dropping it would not compile.
        if st and not DECL_START.match(m) and "{" not in m and "}" not in m and not re.match(r"\s*OG_\w*TRY\b", m) \
                and _starts_statement(mlines, ln):
            # The statement as written: the masked line has its string
            # literals blanked (same length), so take the span from the source.
            col = len(st.group(1))
            out.append(("drop", ln, col, line[col:col + len(st.group(2))] + ";", "(void)0;"))
    res = []
    for op, ln, col, old, new in out:
        mid = "%s:%d:%d:%s" % (rel, ln, col + 1, op)
        res.append({"id": mid, "file": rel, "line": ln, "column": col + 1, "operator": op, "from": old, "to": new,
                    "source": lines[ln - 1].strip()})
    return res


def all_mutants():
    ms = []
    for f in core_files():
        ms += mutants_of(f)
    seen = set()
    out = []
    for m in ms:
        if m["id"] in seen:
            m["id"] += ":" + m["to"]
        seen.add(m["id"])
        out.append(m)
    return out


def equivalents(mutants):
    """The entries of docs/mutation-equivalent.toml that still match a mutant
    of the current source (by id and line text)."""
    if not os.path.exists(EQUIVALENT):
        return {}
    with open(EQUIVALENT, "rb") as f:
        data = tomllib.load(f)
    current = {m["id"]: m for m in mutants}
    out = {}
    for e in data.get("mutant", []):
        m = current.get(e["id"])
        if m is not None and m["source"] == e.get("source", "").strip():
            out[e["id"]] = e
    return out


def sample(mutants, n, seed):
    """A fixed sample: the same n mutants for the same source and seed, spread
    over the operators."""
    rnd = random.Random(seed)
    by_op = {}
    for m in mutants:
        by_op.setdefault(m["operator"], []).append(m)
    for v in by_op.values():
        rnd.shuffle(v)
    out = []
    ops = sorted(by_op)
    while len(out) < n and any(by_op.values()):
        for op in ops:
            if by_op[op] and len(out) < n:
                out.append(by_op[op].pop())
    return sorted(out, key=lambda m: m["id"])


def prepare(log, oracle=False, flags=MUTATION_FLAGS):
    """Copies the tree and builds the kill suite once, unmutated (with the
    exact oracle's tests when `oracle`), with the compiler flags `flags`."""
    global TARGETS
    TARGETS = SUITE_TARGETS + (ORACLE_TARGETS if oracle else [])
    if os.path.isdir(TREE):
        for d in ("src", "include", "tests", "properties", "fuzz", "proofs", "scenarios", "docs", "bench", "scripts"):
            shutil.rmtree(os.path.join(TREE, d), ignore_errors=True)
    os.makedirs(TREE, exist_ok=True)
    # Fresh modification times (copyfile, not copy2): a source older than an
    # object left by an earlier run would otherwise not be rebuilt, and the
    # mutants would be judged against a stale core. ccache keeps it cheap.
    for d in ("src", "include", "tests", "properties", "fuzz", "proofs", "scenarios", "docs", "bench", "scripts"):
        shutil.copytree(os.path.join(ROOT, d), os.path.join(TREE, d), copy_function=shutil.copyfile)
    for f in ("CMakeLists.txt",):
        shutil.copyfile(os.path.join(ROOT, f), os.path.join(TREE, f))
    bdir = os.path.join(TREE, "build")
    cfg = ["cmake", "-S", TREE, "-B", bdir, "-G", "Ninja", "-DCMAKE_CXX_COMPILER_LAUNCHER=env;CCACHE_BASEDIR=" + TREE + ";ccache",
           "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_CXX_FLAGS_RELEASE=" + flags, "-DOCTOGUARD_BUILD_ORACLE=" + ("ON" if oracle else "OFF")]
    with open(log, "w") as f:
        subprocess.run(cfg, stdout=f, stderr=subprocess.STDOUT, check=True)
        p = subprocess.run(["cmake", "--build", bdir, "-j2", "--target", *TARGETS], stdout=f, stderr=subprocess.STDOUT)
        if p.returncode != 0:
            raise RuntimeError("the unmutated copy does not build (%s)" % log)
        missing = not_built(bdir)
        if missing:
            raise RuntimeError("test executables configured in the mutation tree but not built, so their tests would be left "
                               "out of the kill suite silently: %s (add them to mutation.SUITE_TARGETS or ORACLE_TARGETS)"
                               % ", ".join(missing))
        t0 = time.time()
        p = subprocess.run(["ctest", "--test-dir", bdir, "-j2", *KILL_CTEST], stdout=f, stderr=subprocess.STDOUT)
        if p.returncode != 0:
            f.flush()
            with open(log) as g:
                bad = sorted({"%s (%s)" % mt.groups() for mt in FAILED_LINE.finditer(g.read())})
            raise RuntimeError("the kill suite fails on the unmutated core (%s): %s; no mutant could be judged"
                               % (log, ", ".join(bad) or "see the log"))
        baseline = time.time() - t0
    return bdir, baseline


NOT_BUILT = re.compile(r"^\s*Test\s+#\d+: (\w+?)_NOT_BUILT", re.M)


def not_built(bdir):
    """The test executables configured in a build tree whose tests were not
    discovered because they were not built: catch_discover_tests lists a
    placeholder test <target>_NOT_BUILT-<hash> for each."""
    out = subprocess.run(["ctest", "--test-dir", bdir, "-N"], capture_output=True, text=True).stdout
    return sorted(set(NOT_BUILT.findall(out)))


def test_cap(baseline):
    """The most a mutant's kill suite may take: a mutant that makes the suite
    run this long (a loop that no longer ends, work gone quadratic) is
    stopped and counted as timed out. Three times the unmutated suite, and
    at least 90 s: well beyond the machine's noise, far below the tests' own
    TIMEOUT properties (120-300 s), which would otherwise be waited out."""
    return max(90.0, 3.0 * baseline)


def apply(m, text):
    lines = text.split("\n")
    line = lines[m["line"] - 1]
    c = m["column"] - 1
    if line[c:c + len(m["from"])] != m["from"]:
        raise ValueError("mutant %s does not match its source" % m["id"])
    lines[m["line"] - 1] = line[:c] + m["to"] + line[c + len(m["from"]):]
    return "\n".join(lines)


FAILED_LINE = re.compile(r"\d+/\d+ Test\s+#\d+: (.+?) \.{3,}.*?(Failed|Exception|Timeout|aborted|SEGFAULT|Not Run)")


# The test that killed the last mutant: ctest runs it first in the next suite
# (kill_order). Mutants of one line are judged one after another, and the
# test that kills one often kills the next.
LAST_KILLER = {"name": ""}


def kill_order(bdir):
    """Sets the order ctest runs the kill suite in. ctest -j runs the tests
    that failed last time first, then the others by the cost it recorded,
    the most costly first, and ctest 3.25 records no cost for a name with a
    space (it cuts the name there), so the fuzz, CLI and picture tests ran
    before every unit test: a mutant that a unit test kills in 0.1 s waited
    8 s for them (found on the re-judged monitor.cpp survivors). With no
    costs the tests run in their numbered order, the fast unit tests first;
    the last killer, named as failed, runs before them. The order changes
    only how soon a failure is seen, never whether: a survivor runs every
    selected test either way."""
    d = os.path.join(bdir, "Testing", "Temporary")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "CTestCostData.txt"), "w", encoding="utf-8") as f:
        f.write("---\n" + (LAST_KILLER["name"] + "\n" if LAST_KILLER["name"] else ""))


def kill_suite(bdir, lf, cap, numbers=None, env=None):
    """Runs the kill suite and stops it at the first failing test: ctest's
    --stop-on-failure waits for the tests still running (a mutant that hangs
    two tests would cost both their TIMEOUTs), so the output is read line by
    line and the whole process group is ended at the first failure. Returns
    (status, the failing test's name)."""
    kill_order(bdir)
    p = subprocess.Popen(["ctest", "--test-dir", bdir, "-j2", *selection_args(numbers)], stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, start_new_session=True, env=env)
    deadline = time.time() + cap
    killer, status = "", None
    fd = p.stdout.fileno()
    buf = b""
    ended = False
    try:
        while status is None:
            left = deadline - time.time()
            if left <= 0:
                status = "timeout"
                break
            ready, _, _ = select.select([fd], [], [], min(left, 1.0))
            if not ready:
                continue
            chunk = os.read(fd, 65536)
            if not chunk:  # the suite ended by itself
                ended = True
                break
            lf.write(chunk.decode("utf-8", "replace"))
            buf += chunk
            *lines, buf = buf.split(b"\n")
            for line in lines:
                mt = FAILED_LINE.search(line.decode("utf-8", "replace"))
                if mt:
                    killer, status = mt.group(1).strip(), "killed"
                    break
    finally:
        if not ended:
            try:
                os.killpg(p.pid, 9)
            except ProcessLookupError:
                pass
        p.wait()
        p.stdout.close()
    if status is None:
        status = "killed" if p.returncode != 0 else "survived"
    if status == "killed" and killer:
        LAST_KILLER["name"] = killer
    if status == "timeout":
        lf.write("\nmutation: the kill suite ran past its cap of %.0f s and was stopped\n" % cap)
    return status, killer


def run_one(m, bdir, logdir, cap=90.0, build_timeout=900, numbers=None, targets=None):
    """Builds mutant m and runs the kill suite on it: the whole suite, or
    only the tests numbered `numbers` (the ones that execute its line). Only
    `targets` are built when given: ninja brings every requested target up
    to date with the mutated source, and the executables not requested are
    not run."""
    path = os.path.join(TREE, m["file"])
    with open(path, encoding="utf-8") as f:
        orig = f.read()
    t0 = time.time()
    log = os.path.join(logdir, re.sub(r"[^\w.-]", "_", m["id"]) + ".log")
    killer = ""
    try:
        with open(path, "w", encoding="utf-8") as f:
            f.write(apply(m, orig))
        with open(log, "w") as lf:
            try:
                p = subprocess.run(["cmake", "--build", bdir, "-j2", "--target", *(targets or TARGETS)], stdout=lf,
                                   stderr=subprocess.STDOUT, timeout=build_timeout)
                built = p.returncode == 0
            except subprocess.TimeoutExpired:
                built = False
            if not built:
                status = "stillborn"
            else:
                lf.flush()
                status, killer = kill_suite(bdir, lf, cap, numbers)
    finally:
        with open(path, "w", encoding="utf-8") as f:
            f.write(orig)
    return dict(m, status=status, seconds=round(time.time() - t0, 1), killed_by=killer, engine="classic",
                log=os.path.relpath(log, os.path.dirname(logdir)))


def run_switched(m, bdir, logdir, cap=90.0, numbers=None):
    """Runs the kill suite on mutant m of a schematized tree (schemata.py):
    nothing is built, the mutant is chosen by OCTOGUARD_MUTANT."""
    t0 = time.time()
    log = os.path.join(logdir, re.sub(r"[^\w.-]", "_", m["id"]) + ".log")
    with open(log, "w") as lf:
        lf.write("mutation: %s=%d in the schematized tree (nothing built)\n" % (schemata.ENV, m["number"]))
        lf.flush()
        status, killer = kill_suite(bdir, lf, cap, numbers, env=dict(os.environ, **{schemata.ENV: str(m["number"])}))
    return dict(m, status=status, seconds=round(time.time() - t0, 1), killed_by=killer, engine="schemata",
                log=os.path.relpath(log, os.path.dirname(logdir)))


PASSED_LINE = re.compile(r"Test\s+#(\d+): .+? \.{3,}\s+Passed\s+([\d.]+) sec")


def test_seconds(log_text):
    """From a ctest log: ctest number -> seconds of each test that passed."""
    return {int(a): float(b) for a, b in PASSED_LINE.findall(log_text)}


def cap_for(numbers, seconds, cap):
    """The cap for a mutant's selection: three times what its tests took
    unmutated (two at a time: the longest, or half their sum), at least
    20 s; the whole suite's cap when the selection is the whole suite or a
    test's time is not known. A mutant that loops would otherwise cost the
    whole suite's cap although its tests take a second."""
    if not numbers or any(n not in seconds for n in numbers):
        return cap
    d = [seconds[n] for n in numbers]
    return min(cap, max(20.0, 3.0 * max(max(d), sum(d) / 2.0)))


def unswitched_env():
    """The environment with no mutant chosen."""
    env = dict(os.environ)
    env.pop(schemata.ENV, None)
    return env


# --- test selection by per-test coverage --------------------------------------
#
# The full profile runs each mutant against the tests that execute its line,
# not the whole suite (Stryker's "perTest" coverage analysis): a test that
# never executes the mutated line runs the same code as on the unmutated
# core, so it cannot tell the mutant apart. Three kinds of line have no such
# argument, and their mutants run the whole suite: lines of headers (inline
# and template code, compiled into many units), lines that say constexpr
# (evaluated at compile time, where no counter sees them) and lines the
# coverage build did not instrument (a declaration, a constant's initializer).
# A mutant on an instrumented line that no test executes survives without
# being built or run: no test can observe it.


def listing(bdir, *args):
    """ctest -N in a build tree: [(number as shown, name)]."""
    out = subprocess.run(["ctest", "--test-dir", bdir, "-N", *args], capture_output=True, text=True, check=True).stdout
    return [(int(mt.group(1)), mt.group(2).strip()) for mt in re.finditer(r"^\s*Test\s+#(\d+): (.+)$", out, re.M)]


def kill_tests(bdir):
    """The kill suite's tests in a build tree: name -> ctest number, the
    number of the test in the whole, unfiltered list. ctest 3.25 numbers
    differently under filters: with -E the numbers shown are counted after
    the exclusion, and with -L and -E an -I index counts the filtered list,
    so a number read from a filtered listing selects another test (found
    with the schemata runner: the per-test coverage and the selections of
    the full profile had run the wrong tests past the first excluded one).
    Unfiltered, the number shown is the one -I selects."""
    names = {name for _, name in listing(bdir, *KILL_FILTER)}
    return {name: num for num, name in listing(bdir) if name in names}


def selection_args(numbers):
    """ctest's arguments for the kill suite, or for only the tests numbered
    `numbers` (kill_tests' numbers: no filter may be given with them)."""
    if not numbers:
        return list(KILL_CTEST)
    return [*RUN_OPTIONS, "-I", "0,0,0," + ",".join(str(n) for n in sorted(numbers))]


def test_targets(bdir):
    """The build target each kill-suite test runs: name -> target, or None
    when the test runs something else (a script, cmake), which may use any
    executable."""
    p = subprocess.run(["ctest", "--test-dir", bdir, "--show-only=json-v1", *KILL_FILTER], capture_output=True, text=True, check=True)
    exe_target = {"octoguard": "octoguard_cli"}
    for t in SUITE_TARGETS + ORACLE_TARGETS:
        exe_target.setdefault(t, t)
    out = {}
    for t in json.loads(p.stdout).get("tests", []):
        cmd = t.get("command") or [""]
        if os.path.basename(cmd[0]) == "cmake" and any("/tests/layout/" in a for a in cmd[1:]):
            out[t["name"]] = ""  # the layout checks read the sources and run no executable of ours
        else:
            out[t["name"]] = exe_target.get(os.path.basename(cmd[0]))
    return out


def targets_for(numbers_selected, names_by_number, targets):
    """The targets to build for the selected tests: SUITE_TARGETS when any
    of them runs something other than one of the suite's executables."""
    need = set()
    for n in numbers_selected:
        t = targets.get(names_by_number.get(n))
        if t is None:
            return None
        if t:
            need.add(t)
    return sorted(need)


def core_ignore():
    """llvm-cov's filter: every file but the production code."""
    return ["-ignore-filename-regex", r"^(?!%s/(src/core|src/io|include/octoguard)/)" % re.escape(ROOT)]


def parse_lcov(text):
    """llvm-cov export -format=lcov: per source file, the lines (DA) and the
    branch outcomes (BRDA) with their counts."""
    files, cur = [], None
    for line in text.splitlines():
        if line.startswith("SF:"):
            cur = {"file": os.path.relpath(line[3:], ROOT), "lines": {}, "branches": []}
            files.append(cur)
        elif cur is None:
            continue
        elif line.startswith("DA:"):
            ln, cnt = line[3:].split(",")[:2]
            cur["lines"][int(ln)] = max(int(cnt), cur["lines"].get(int(ln), 0))  # a line of several instantiations
        elif line.startswith("BRDA:"):
            ln, block, br, taken = line[5:].split(",")
            cur["branches"].append((int(ln), "%s.%s" % (block, br), 0 if taken == "-" else int(taken)))
        elif line == "end_of_record":
            cur = None
    return files


def lcov_lines(text):
    """From an lcov export: the instrumented lines and the executed ones, as
    "file:line" keys (file relative to the repository)."""
    seen, ran = set(), set()
    for fd in parse_lcov(text):
        for ln, cnt in fd["lines"].items():
            key = "%s:%d" % (fd["file"], ln)
            seen.add(key)
            if cnt > 0:
                ran.add(key)
    return seen, ran


def test_coverage(cov_bdir, objargs, work, llvm_cov, llvm_profdata, jobs=2, log=None):
    """Runs each kill-suite test alone in the coverage tree (clang 19,
    -fprofile-instr-generate) and records the lines of the core it executes.
    Returns {"tests": n, "instrumented": [keys], "by_line": {key: [test names]},
    "no_profile": [tests that wrote no profile]}."""
    tests = kill_tests(cov_bdir)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    ignore = core_ignore()

    def one(item):
        name, num = item
        d = os.path.join(work, "t%d" % num)
        os.makedirs(d)
        env = dict(os.environ, LLVM_PROFILE_FILE=os.path.join(d, "%p-%m.profraw"))
        subprocess.run(["ctest", "--test-dir", cov_bdir, "-I", "%d,%d" % (num, num), "--timeout", "900"], env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        raws = glob.glob(os.path.join(d, "*.profraw"))
        if not raws:
            return name, None, None
        data = os.path.join(d, "t.profdata")
        subprocess.run([llvm_profdata, "merge", "-sparse", "--failure-mode=all", "-o", data, *raws],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        p = subprocess.run([llvm_cov, "export", "-format=lcov", "-instr-profile", data, *objargs, *ignore],
                           capture_output=True, text=True)
        seen, ran = lcov_lines(p.stdout)
        shutil.rmtree(d, ignore_errors=True)
        return name, seen, ran

    instrumented, by_line, missing = set(), {}, []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for name, seen, ran in pool.map(one, sorted(tests.items(), key=lambda kv: kv[1])):
            if seen is None:
                missing.append(name)
                continue
            instrumented |= seen
            for k in ran:
                by_line.setdefault(k, []).append(name)
    return {"tests": len(tests), "names": sorted(tests), "instrumented": sorted(instrumented), "by_line": {k: sorted(v) for k, v in sorted(by_line.items())},
            "no_profile": missing}


def selection_for(m, cov, numbers):
    """The tests mutant m runs against: ("all", None) for the whole suite,
    ("none", []) when no test executes its line, ("covering", [ctest
    numbers in the mutation tree]) for the tests that do, and ("confirm",
    numbers) where the coverage argument is not complete (a header line,
    compiled into units the coverage build may count elsewhere; a constexpr
    line, also evaluated where no counter sees it): those tests first, and
    the whole suite only if the mutant survives them. A selection can only
    make a mutant survive that the whole suite would kill, never the other
    way: a kill is a test that failed."""
    key = "%s:%d" % (m["file"], m["line"])
    partial = m["file"].endswith(".h") or "constexpr" in m["source"]
    if key not in cov["instrumented_set"]:
        return "all", None
    # A test that wrote no profile (its process killed on purpose) may run
    # any line, and so may a test the coverage tree does not have (the
    # exact oracle's, which the mcdc tree does not build): each is in every
    # selection.
    names = sorted(set(cov["by_line"].get(key, [])) | set(cov["no_profile"]) | set(cov.get("absent", [])))
    if not names:
        return ("all", None) if partial else ("none", [])
    if any(n not in numbers for n in names):
        return "all", None  # a covering test the mutation tree lacks: be safe
    return ("confirm" if partial else "covering"), sorted(numbers[n] for n in names)


def source_hash():
    h = hashlib.sha256()
    for f in core_files():
        with open(os.path.join(ROOT, f), "rb") as fh:
            h.update(f.encode() + b"\0" + fh.read())
    return h.hexdigest()


def file_hashes():
    """sha256 of each file the runner can mutate, as it is in the checkout."""
    out = {}
    for f in core_files():
        with open(os.path.join(ROOT, f), "rb") as fh:
            out[f] = hashlib.sha256(fh.read()).hexdigest()
    return out


STOPPED = os.path.join(ROOT, "docs", "mutation-runs", "stopped")
STOPPED_FORMAT = "octoguard-stopped-mutation-run/1"


def identity(m):
    """A short fingerprint of what mutant m changes (file, line, column, the
    text replaced and the replacement, the original line): a kill kept in a
    stopped-run file carries only to a mutant with the same fingerprint."""
    key = json.dumps([m.get(k) for k in ("file", "line", "column", "from", "to", "source")])
    return hashlib.sha256(key.encode()).hexdigest()[:16]


def _failure(text, killer):
    """The first line of a ctest log that names test `killer` failing, and
    how it failed (Failed, Exception, Timeout, ...): (line, how) or None."""
    for mt in FAILED_LINE.finditer(text):
        if mt.group(1).strip() == killer:
            start = text.rfind("\n", 0, mt.start()) + 1
            end = text.find("\n", mt.end())
            return text[start:end if end >= 0 else len(text)].strip(), mt.group(2)
    return None


def _stopped_dir(d):
    """(run.json, rows with each kill's failing line) of a stopped run's
    bundle directory d."""
    mdir = os.path.join(d, "mutation")
    with open(os.path.join(mdir, "run.json"), encoding="utf-8") as f:
        info = json.load(f)
    with open(os.path.join(mdir, "progress.jsonl"), encoding="utf-8") as f:
        rows = [json.loads(line) for line in f if line.strip()]
    for res in rows:
        if res.get("status") != "killed":
            continue
        try:
            with open(os.path.join(mdir, res.get("log", "")), encoding="utf-8", errors="replace") as f:
                res["failure"] = _failure(f.read(), res.get("killed_by", ""))
        except OSError:
            res["failure"] = None
    return info, rows


def keep_stopped(dirs):
    """A stopped run's kills in a form kept with the source
    (docs/mutation-runs/stopped/NAME.json, scripts/evidence.py
    --keep-stopped): a run takes several sittings, and a machine that is
    replaced between them loses its bundle directories. Per run directory:
    its commit, the SHA-256 of each file with a kept kill, and per kill the
    mutant's id and fingerprint, the test that killed it and that test's
    line of the log. Only kills by a failing test are kept (the rules of
    carried_kills: a timeout is judged again); survivors are not kept, as
    they are always judged again."""
    parts = []
    for d in dirs:
        try:
            info, rows = _stopped_dir(d)
        except (OSError, ValueError) as e:
            raise ValueError("--keep-stopped %s: no stopped run there (%s)" % (d, e))
        kills = {}
        for res in rows:
            f = res.get("failure")
            if res.get("status") != "killed" or not f or f[1] == "Timeout":
                continue
            kills[res["id"]] = {"id": res["id"], "file": res["file"], "identity": identity(res), "killed_by": res["killed_by"],
                                "failure_line": f[0], "engine": res.get("engine", ""),
                                "judged_on": res.get("carried_from", {}).get("commit", info.get("commit", ""))}
        files = sorted({k["file"] for k in kills.values()})
        parts.append({"commit": info.get("commit", ""), "selection": info.get("selection", ""), "files": info.get("files", ""),
                      "file_sha256": {f: info.get("file_sha256", {}).get(f, "") for f in files},
                      "judged": len(rows), "kills": [kills[i] for i in sorted(kills)]})
    return {"format": STOPPED_FORMAT, "parts": parts}


def stopped_text(kept):
    """keep_stopped's result as the file's text: one kill a line, so that a
    later sitting's file differs from the last by the lines it adds."""
    lines = ['{"format": %s, "parts": [' % json.dumps(kept["format"])]
    for k, part in enumerate(kept["parts"]):
        head = {x: part[x] for x in sorted(part) if x != "kills"}
        lines.append(("," if k else "") + json.dumps(head, sort_keys=True)[:-1] + ', "kills": [')
        lines += [("," if j else "") + json.dumps(x, sort_keys=True) for j, x in enumerate(part["kills"])]
        lines.append("]}")
    return "\n".join(lines) + "\n]}\n"


def _stopped_file(path):
    """The parts of a kept stopped-run file, as (info, rows) pairs shaped like
    a run directory's."""
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    if data.get("format") != STOPPED_FORMAT:
        raise ValueError("%s is not a %s file" % (path, STOPPED_FORMAT))
    out = []
    for part in data["parts"]:
        info = {"commit": part.get("commit", ""), "file_sha256": part.get("file_sha256", {})}
        rows = []
        for k in part.get("kills", []):
            how = FAILED_LINE.search(k.get("failure_line", ""))
            rows.append(dict(k, status="killed", failure=(k.get("failure_line", ""), how.group(2) if how else None)))
        out.append((info, rows))
    return out


def carried_kills(dirs, chosen, numbers, hashes, logdir):
    """The kills an earlier, stopped run left that this run need not judge
    again (--mutation-resume: a bundle directory with mutation/run.json and
    progress.jsonl, or a stopped-run file kept with the source,
    keep_stopped). A kill is carried only when the mutant's file is byte for
    byte the file judged then (its sha256), the mutant is one this run
    chose, with the same text, the test that killed it is still in the kill
    suite, and that test failed rather than ran out of time (a run frozen
    or starved of the machine ends tests by timeout: those mutants are
    judged again). Survivors are always judged again: the kill suite may
    have grown. The carried kill keeps its log (from a kept file: the
    failing test's line of it), copied into this run's logs, and names the
    commit and run it came from."""
    by_id = {m["id"]: m for m in chosen}
    out = {}
    for d in dirs:
        kept = os.path.isfile(d)
        try:
            parts = _stopped_file(d) if kept else [_stopped_dir(d)]
        except (OSError, ValueError, KeyError) as e:
            raise ValueError("--mutation-resume %s: no stopped run to resume there (%s)" % (d, e))
        for info, rows in parts:
            for res in rows:
                m = by_id.get(res.get("id"))
                if res.get("status") != "killed" or m is None or res["id"] in out:
                    continue
                if kept:
                    if res.get("identity") != identity(m):
                        continue
                elif any(res.get(k) != m[k] for k in ("file", "line", "column", "from", "to", "source")):
                    continue
                if info.get("file_sha256", {}).get(m["file"]) != hashes.get(m["file"]) or res.get("killed_by") not in numbers:
                    continue
                f = res.get("failure")
                if not f or f[1] in (None, "Timeout"):
                    continue
                name = re.sub(r"[^\w.-]", "_", m["id"]) + ".log"
                dest = os.path.join(logdir, name)
                if kept:
                    with open(dest, "w", encoding="utf-8") as fh:
                        fh.write("mutation: a kill carried from %s (judged on commit %s); the failing test's line of its "
                                 "log:\n%s\n" % (os.path.relpath(d, ROOT), res.get("judged_on", info["commit"]), f[0]))
                    res = dict(m, status="killed", killed_by=res["killed_by"], engine=res.get("engine", ""), seconds=0.0)
                else:
                    shutil.copyfile(os.path.join(d, "mutation", res["log"]), dest)
                    res = {k: v for k, v in res.items() if k != "failure"}
                out[m["id"]] = dict(res, log=os.path.relpath(dest, os.path.dirname(logdir)),
                                    carried_from={"commit": info.get("commit", ""), "run": os.path.abspath(d)})
    return out
