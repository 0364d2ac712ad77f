"""Confidence in the tools (docs/tools.toml): the records' checks, and the
scan of the measured code for the constructs of the tools' known problems.

scan() reads src/core, src/io and include/octoguard with comments and
literals removed, and finds per construct the lines that contain it:
  constant_condition  a literal true/false or a k-constant as a whole operand of && or ||
  bool_equality       == or != between two boolean names (declared bool, or literals)
  negation            a ! on a line of a decision with && or ||
  single_condition    an if whose condition has no && or ||"""
import os
import re
import tomllib

from . import requirements as rq
from .source import code_mask

TOML = os.path.join(rq.ROOT, "docs", "tools.toml")
SCANNED = ("src/core", "src/io", "include/octoguard")
CONSTRUCTS = ("constant_condition", "bool_equality", "negation", "single_condition")
TOKEN = re.compile(r"[A-Za-z_]\w*|\d[\w.]*|&&|\|\||==|!=|<=|>=|->|::|[^\s\w]")


class ToolError(Exception):
    pass


def load(path=TOML):
    with open(path, "rb") as f:
        return tomllib.load(f)


def strip(text):
    """Comments, string and character literals blanked, line breaks kept: the
    mutation tools' own reading of C++ (source.code_mask)."""
    return code_mask(text)


def _tokens(text):
    out = []
    for ln, line in enumerate(text.split("\n"), 1):
        out += [(m.group(0), ln) for m in TOKEN.finditer(line)]
    return out


def _bool_names(texts):
    names = set()
    for t in texts:
        names |= set(re.findall(r"\bbool\s+(\w+)", t))
    return names - {"operator"}


OPERAND_EDGE = {"(", ")", "&&", "||", "!", ";", "?", ":", "return", "=", ",", "{", "}"}


def scan_text(text, bools, where):
    """{construct: [where:line]} of one file's stripped text."""
    found = {c: [] for c in CONSTRUCTS}
    toks = _tokens(text)
    for i, (t, ln) in enumerate(toks):
        if t in ("&&", "||"):
            j = i - 1
            while j >= 0 and toks[j][0] == ")":
                j -= 1
            k = i + 1
            while k < len(toks) and toks[k][0] in ("(", "!"):
                k += 1
            for a, edge in ((j, j - 1), (k, k + 1)):
                if 0 <= a < len(toks) and re.fullmatch(r"true|false|k[A-Z]\w*", toks[a][0]) and \
                        (edge < 0 or edge >= len(toks) or toks[edge][0] in OPERAND_EDGE):
                    found["constant_condition"].append("%s:%d" % (where, toks[a][1]))
        elif t in ("==", "!="):
            left = toks[i - 1][0] if i > 0 else ""
            right = toks[i + 1][0] if i + 1 < len(toks) else ""
            if (left in bools or left in ("true", "false")) and (right in bools or right in ("true", "false")):
                found["bool_equality"].append("%s:%d" % (where, ln))
        elif t == "if" and i + 1 < len(toks) and toks[i + 1][0] == "(":
            depth, k, logical = 0, i + 1, False
            while k < len(toks):
                if toks[k][0] == "(":
                    depth += 1
                elif toks[k][0] == ")":
                    depth -= 1
                    if depth == 0:
                        break
                elif toks[k][0] in ("&&", "||"):
                    logical = True
                k += 1
            if not logical:
                found["single_condition"].append("%s:%d" % (where, ln))
    for ln, line in enumerate(text.split("\n"), 1):
        if re.search(r"!(?!=)", line) and re.search(r"&&|\|\|", line):
            found["negation"].append("%s:%d" % (where, ln))
    return found


def scan(root=rq.ROOT, dirs=SCANNED):
    files = []
    for d in dirs:
        for dirpath, _, names in os.walk(os.path.join(root, d)):
            files += [os.path.join(dirpath, n) for n in sorted(names) if n.endswith((".cpp", ".h", ".hpp"))]
    texts = {}
    for f in sorted(files):
        with open(f, encoding="utf-8", errors="replace") as fh:
            texts[os.path.relpath(f, root)] = strip(fh.read())
    bools = _bool_names(texts.values())
    out = {c: [] for c in CONSTRUCTS}
    for rel, t in texts.items():
        for c, locs in scan_text(t, bools, rel).items():
            out[c] += locs
    return out


def check_known_problems(data, found):
    """Each known problem's `exposed` against the scan (messages; empty: agree)."""
    problems = []
    for kp in data.get("known_problem", []):
        c = kp.get("construct")
        if c not in CONSTRUCTS:
            problems.append("%s: construct %r is not one the scan knows (%s)" % (kp.get("id"), c, ", ".join(CONSTRUCTS)))
            continue
        if bool(found[c]) != bool(kp.get("exposed")):
            problems.append("%s says exposed = %s, but the scan finds %d line(s) with %s%s" % (
                kp["id"], str(kp.get("exposed")).lower(), len(found[c]), c,
                (": " + ", ".join(found[c][:5])) if found[c] else ""))
    return problems


def check_records(data, version_keys, test_names):
    """Every tool record complete, every manifest tool covered, every
    noticed_by pattern matching a test, every operational requirement's case
    a test."""
    problems = []
    covered = set()
    tools = {t.get("id") for t in data.get("tool", [])}
    for t in data.get("tool", []):
        for k in ("id", "name", "used_for", "if_wrong", "cross_check"):
            if not t.get(k):
                problems.append("tool %s has no %s" % (t.get("id", "?"), k))
        if not t.get("noticed_by"):
            problems.append("tool %s: nothing would notice it failing (noticed_by)" % t.get("id"))
        for pat in t.get("noticed_by", []):
            if not rq.match_tests(pat, {n: "" for n in test_names}):
                problems.append("tool %s: noticed_by %r matches no test" % (t.get("id"), pat))
        covered |= set(t.get("versions", []))
    for k in sorted(set(version_keys) - covered):
        problems.append("the manifest records %r, which no tool record covers" % k)
    for kp in data.get("known_problem", []):
        if kp.get("tool") not in tools:
            problems.append("known problem %s names tool %r, which has no record" % (kp.get("id"), kp.get("tool")))
        for k in ("title", "what_we_do"):
            if not kp.get(k):
                problems.append("known problem %s has no %s" % (kp.get("id"), k))
    for tor in data.get("operational_requirement", []):
        if tor.get("case") not in test_names:
            problems.append("%s: its case %r is not a test" % (tor.get("id"), tor.get("case")))
        if not tor.get("expected"):
            problems.append("%s states no expected result" % tor.get("id"))
    return problems
