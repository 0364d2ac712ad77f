"""Mutant schemata: every mutant of the core compiled into one build.

The classic runner (mutation.run_one) writes one mutant into the source,
rebuilds its translation unit and relinks every executable: 8 to 12 s a
mutant here, about 14 machine-hours for the whole core. A mutant schema
(Untch, Offutt and Harrold, "Mutation analysis using mutant schemata",
ISSTA 1993; the technique of Dextool and of mull's "mutant schemata")
writes all the mutants of a file into it at once, each behind a run-time
switch, so the tree is built once and a mutant costs only its tests:

    x = a + b;   ->   x = (::octoguard_mutant::active() == 17 ? (a - b) : (a + b));
    f(x);        ->   { if (::octoguard_mutant::active() != 18) { f(x); } }

The switch reads the environment variable OCTOGUARD_MUTANT once; unset (or
0), every choice takes the original text, so the schematized tree is the
unmutated core, and the kill suite must pass on it before any mutant is
judged. The conditional operator evaluates only the branch it chooses, so a
mutant behaves exactly as the same mutation written into the source.

Where a mutation does not fit an expression the switch can choose (a template
argument, a case label, an enumerator, a constexpr context, two branches
of different types such as Eigen's expression templates), the schematized
tree does not compile (or the pre-filter knows it would not): the compiler's error lines name the
mutants, which are taken out of the schema and judged by the classic
runner instead. No mutant is lost: each is judged one way or the other,
and mutants.json says which ("engine").

Line numbers are kept: a variant written into the schema has its newlines
and comments removed, the original keeps them, and the preamble ends in a
#line directive, so the compiler's diagnostics and the coverage build's
"file:line" keys mean the same lines.
"""
import os
import re

from .source import code_mask

ENV = "OCTOGUARD_MUTANT"
SWITCH = "::octoguard_mutant::active()"
PLAIN = "::octoguard_mutant::plain"
PREAMBLE = (
    "#ifndef OCTOGUARD_MUTANT_SCHEMA\n"
    "#define OCTOGUARD_MUTANT_SCHEMA\n"
    "#include <atomic>\n"
    "#include <cstdlib>\n"
    "#include <type_traits>\n"
    "#include <utility>\n"
    "namespace octoguard_mutant {\n"
    "// -1 until the environment is read; constant-initialized, so a switch met\n"
    "// during another file's static initialization reads it too.\n"
    "inline std::atomic<int> chosen{-1};\n"
    "[[gnu::noinline, gnu::cold]] inline int read_environment() noexcept {\n"
    "  const char* s = std::getenv(\"" + ENV + "\");\n"
    "  const int v = s == nullptr ? 0 : std::atoi(s);\n"
    "  chosen.store(v < 0 ? 0 : v, std::memory_order_relaxed);\n"
    "  return v < 0 ? 0 : v;\n"
    "}\n"
    "[[gnu::always_inline]] inline int active() noexcept {\n"
    "  const int c = chosen.load(std::memory_order_relaxed);\n"
    "  return c >= 0 ? c : read_environment();\n"
    "}\n"
    "// A choice between two expressions of different types (Eigen's expression\n"
    "// templates: a + b and a - b are two types) is made between their values.\n"
    "template <class T>\n"
    "auto plain(T&& x) {\n"
    "  using U = std::remove_cvref_t<T>;\n"
    "  if constexpr (requires { typename U::PlainObject; }) return typename U::PlainObject(std::forward<T>(x));\n"
    "  else return U(std::forward<T>(x));\n"
    "}\n"
    "}  // namespace octoguard_mutant\n"
    "#endif\n")

OPEN, CLOSE = "([{", ")]}"
PREFIX = re.compile(r"\s*(?:else\b|do\b|return\b|co_return\b|throw\b|case\b[^:?]*:(?!:)|default\s*:(?!:))\s*")
HEAD = re.compile(r"\s*(?:else\s+)?(?:if|while|for|switch)\b\s*(?:constexpr\b\s*)?\(")
ASSIGN = re.compile(r"(?<![=<>!])(?:[-+*/%&|^]|<<|>>)?=(?!=)")


def comment_free(text):
    """The text with its comments blanked (same length, newlines kept);
    string and character literals kept."""
    return code_mask(text, strings=False)


def _unmatched(m, indices, inward, outward, default):
    """The first index of `indices` whose character in m is an `outward`
    bracket not matched by an `inward` one met before it; `default` if none."""
    depth = 0
    for i in indices:
        c = m[i]
        if c in inward:
            depth += 1
        elif c in outward:
            if depth == 0:
                return i
            depth -= 1
    return default


def _enclosing(m, pos):
    """The innermost bracket pair around pos in the masked text m:
    (opener index or -1, closer index or len(m))."""
    return (_unmatched(m, range(pos - 1, -1, -1), CLOSE, OPEN, -1),
            _unmatched(m, range(pos, len(m)), OPEN, CLOSE, len(m)))


def _depth0(m, lo, hi):
    """The indices in [lo, hi) at bracket depth 0 relative to lo, with the
    kind of each nested group's closer ('}' etc.) reported at its index."""
    out, depth = [], 0
    for i in range(lo, hi):
        c = m[i]
        if c in OPEN:
            if depth == 0:
                out.append((i, c))
            depth += 1
        elif c in CLOSE:
            depth -= 1
            if depth == 0:
                out.append((i, c))
        elif depth == 0:
            out.append((i, c))
    return out


def segment(m, pos, end):
    """The expression around the text [pos, end) that a switch can choose:
    the comma, semicolon or block separated piece of the innermost bracket
    group, without a leading keyword or control head, and right of its
    assignment. Returns (start, stop) or None."""
    o, c = _enclosing(m, pos)
    block = o < 0 or m[o] == "{"
    lo, hi = o + 1, c
    # the separators at depth 0 of the group: , ; and, in a block, the
    # braces of nested blocks
    start, stop = lo, hi
    for i, ch in _depth0(m, lo, hi):
        sep = ch in ",;" or (block and ch in "{}")
        if not sep:
            continue
        if i < pos:
            start = i + 1
        elif i >= end:
            stop = i
            break
    if "#" in m[start:stop]:
        return None  # a preprocessor line inside the expression
    # a leading keyword, label or control head
    while True:
        mt = PREFIX.match(m, start)
        if mt and mt.end() <= pos:
            start = mt.end()
            continue
        mt = HEAD.match(m, start)
        if mt:
            _, close = _enclosing(m, mt.end())
            if close < pos:
                start = close + 1
                continue
        break
    # right of the first assignment at depth 0 (=, +=, <<= and the like;
    # not ==, <=, >=, !=)
    for i, ch in _depth0(m, start, stop):
        if i >= pos:
            break
        if ch != "=" or m[i + 1:i + 2] == "=":
            continue
        before = m[i - 2:i] if i >= 2 else m[:i]
        if before[-1:] in ("=", "!") or (before[-1:] in ("<", ">") and before not in ("<<", ">>")):
            continue
        start = i + 1
        break
    while start < stop and m[start].isspace():
        start += 1
    while stop > start and m[stop - 1].isspace():
        stop -= 1
    if not (start <= pos and end <= stop) or start == stop:
        return None
    if _in_template(m, start, pos, stop):
        return None
    return start, stop


TEMPLATE_OPEN = re.compile(r"(?<=[\w>])<(?![<=])")
TEMPLATE_CLOSE = re.compile(r"(?<![\s-])>(?!=)|(?<=\w)>>(?!=)")


def _in_template(m, start, pos, stop):
    """Whether pos lies inside a template argument list (std::array<double,
    6>, std::get<0>), or the piece holds one it cuts: a switch there would
    not be a constant. The core writes comparisons and shifts with spaces
    around them (the mutation operators only match those), so a < after a
    name and a > without a space before it are angle brackets."""
    depth = 0
    for i in range(start, stop):
        if i == pos and depth > 0:
            return True
        if TEMPLATE_OPEN.match(m, i):
            depth += 1
        elif m.startswith(">>", i) and i > 0 and not m[i - 1].isspace():
            depth -= 2
        elif TEMPLATE_CLOSE.match(m, i) and not m.startswith("->", i - 1) and \
                not (m.startswith(">>", i - 1) and i >= 2 and m[i - 2].isspace()):
            depth -= 1  # (the second > of a shift written with spaces, `c >> 1`, is no bracket)
        if depth < 0:
            return True
    return depth != 0


ENUM = re.compile(r"\benum\b[^;{}]*$")


def _in_enum(m, pos):
    """Whether pos lies in the body of an enumeration (its values are
    constants)."""
    o, _ = _enclosing(m, pos)
    return o >= 0 and m[o] == "{" and ENUM.search(m, max(0, o - 200), o) is not None


CONSTEXPR_HEAD = re.compile(r"\b(?:constexpr|consteval)\b(?!\s*\()")


def _in_constexpr_body(m, pos):
    """Whether pos lies in the body of a constexpr (or consteval) function,
    constructor or lambda: it may be evaluated at compile time, where no
    run-time switch can stand, although its own line does not say so (the
    body of table.h's Directions constructor; found by a run that took 12
    build rounds to take its mutants out one at a time). The head of each
    enclosing brace is read back to the previous `;`, `{` or `}`; an
    `if constexpr (` is not a constexpr function."""
    o = pos
    while True:
        o, _ = _enclosing(m, o)
        if o < 0:
            return False
        if m[o] == "{":
            k = o - 1
            depth = 0
            while k >= 0:
                c = m[k]
                if c == "}" and depth == 0 and re.match(r"\s*[,{]", m[k + 1:k + 200]):
                    # a member initializer's braces (`: d{} {`): skip them
                    k = _unmatched(m, range(k - 1, -1, -1), CLOSE, OPEN, -1) - 1
                    continue
                if c in ";{}" and depth == 0:
                    break
                if c in ")]":
                    depth += 1
                elif c in "([":
                    if depth == 0:
                        break
                    depth -= 1
                k -= 1
            if CONSTEXPR_HEAD.search(m, k + 1, o):
                return True


def _flat(text):
    return re.sub(r"\s*\n\s*", " ", text)


def offsets(text):
    """The offset in text of the start of each line (1-based index)."""
    out = [0, 0]
    for i, ch in enumerate(text):
        if ch == "\n":
            out.append(i + 1)
    return out


def mutant_span(m):
    """(line, column, from, to) of a mutant as the schema writes it: a
    return's literal only, not its keyword."""
    if m["operator"] == "return":
        lit = m["from"].split()[1].rstrip(";")
        return m["line"], m["column"] + len("return "), lit, m["to"].split()[1].rstrip(";")
    return m["line"], m["column"], m["from"], m["to"]


def schema(text, mutants, plain=frozenset()):
    """The schematized text of one file and the mutants it holds.

    mutants: dicts as mutation.mutants_of gives them, each with a "number"
    (the switch's value, > 0). Returns (text, held, spans, cols): held is
    the list of numbers written into the schema, spans maps each number to
    the (first, last) line its switch occupies, and cols to the (line, first
    column, end column) of its own branch of the choice, for telling which
    mutant a compiler error is about. A group holding a mutant numbered in
    `plain` chooses between values (PLAIN around each branch): the second
    try for a mutant whose branch had another type."""
    masked = code_mask(text)
    clean = comment_free(text)
    starts = offsets(text)
    exprs, drops = [], []
    for mu in mutants:
        ln, col, old, new = mutant_span(mu)
        pos = starts[ln] + col - 1
        if text[pos:pos + len(old)] != old:
            continue
        if "constexpr" in masked[starts[ln]:starts[ln + 1] if ln + 1 < len(starts) else len(text)] or _in_enum(masked, pos) or \
                _in_constexpr_body(masked, pos):
            continue  # evaluated at compile time: no run-time switch can stand here
        if mu["operator"] == "drop":
            drops.append((pos, pos + len(old), mu))
            continue
        seg = segment(masked, pos, pos + len(old))
        if seg is None:
            continue
        exprs.append((seg, pos, old, new, mu))
    # the widest segments: a segment inside another joins the outer one
    segs = sorted({e[0] for e in exprs}, key=lambda s: (s[0], -s[1]))
    outer, owner = [], {}
    for s in segs:
        if outer and s[0] >= outer[-1][0] and s[1] <= outer[-1][1]:
            owner[s] = outer[-1]
        elif outer and s[0] < outer[-1][1]:
            owner[s] = None  # overlaps without nesting: left to the classic runner
        else:
            outer.append(s)
            owner[s] = s
    groups = {}
    for seg, pos, old, new, mu in exprs:
        o = owner[seg]
        if o is not None:
            groups.setdefault(o, []).append((pos, old, new, mu))
    edits, held, spans, branches = [], [], {}, {}
    for (s, e), items in groups.items():
        orig = text[s:e]
        base = clean[s:e]
        wrap = any(t[3]["number"] in plain for t in items)
        rep, mine = "(", []
        for pos, old, new, mu in sorted(items, key=lambda t: t[3]["number"]):
            k = pos - s
            variant = _flat(base[:k] + new + base[k + len(old):])
            alt = "%s == %d ? (%s) : " % (SWITCH, mu["number"], "%s((%s))" % (PLAIN, variant) if wrap else variant)
            mine.append((mu["number"], len(rep), len(rep) + len(alt)))
            rep += alt
            held.append(mu["number"])
            spans[mu["number"]] = (text.count("\n", 0, s) + 1, text.count("\n", 0, e) + 1)
        rep += "(%s((%s))))" % (PLAIN, orig) if wrap else "(" + orig + "))"
        branches[s] = mine
        edits.append((s, e, rep))
    # dropped statements: a switch around the statement, its expressions
    # already schematized inside
    inserts = []
    for s, e, mu in drops:
        if any(not (s <= a and b <= e) and not (b <= s or a >= e) for a, b in groups):
            continue  # a schematized expression straddles the statement
        inserts.append((s, 1, "{ if (%s != %d) { " % (SWITCH, mu["number"])))
        inserts.append((e, 0, " } }"))
        held.append(mu["number"])
        ln = text.count("\n", 0, s) + 1
        spans[mu["number"]] = (ln, ln)
    # one sweep from the left: at one point, a statement's closing comes
    # before the next one's opening, and both before a replacement there
    events = sorted([(p, order, p, rep) for p, order, rep in inserts] + [(s, 2, e, rep) for s, e, rep in edits])
    out, cursor, length, at = [], 0, 0, []
    for p, order, e, rep in events:
        out.append(text[cursor:p])
        length += p - cursor
        if order == 2:
            at.extend((n, length + lo, length + hi) for n, lo, hi in branches[p])
        out.append(rep)
        length += len(rep)
        cursor = e
    out.append(text[cursor:])
    body = "".join(out)
    cols = {}
    for n, lo, hi in at:  # a branch is on one line (flattened); columns count from 1
        nl = body.rfind("\n", 0, lo)
        cols[n] = (body.count("\n", 0, lo) + 1, lo - nl, hi - nl)
    return body, sorted(held), spans, cols


def write(path, text, mutants, plain=frozenset()):
    """Writes the schema of one file (path: its copy in the mutation tree)."""
    body, held, spans, cols = schema(text, mutants, plain)
    with open(path, "w", encoding="utf-8") as f:
        f.write(PREAMBLE + '#line 1 "%s"\n' % path + body)
    return held, spans, cols


ERROR = re.compile(r"^(/[^:\n]+):(\d+):(?:(\d+):)? (?:fatal )?error:", re.M)
FAILED = re.compile(r"^FAILED: (\S+)", re.M)


def errors(log_text, tree):
    """From a build log: the (file relative to the tree, line, column or 0)
    of each compiler error and "required from" line, and the object files
    that failed."""
    out = set()
    for mt in list(ERROR.finditer(log_text)) + list(REQUIRED.finditer(log_text)):
        p = os.path.normpath(mt.group(1))
        if p.startswith(tree + os.sep):
            out.add((os.path.relpath(p, tree), int(mt.group(2)), int(mt.group(3)) if mt.group(3) else 0))
    return out, FAILED.findall(log_text)


REQUIRED = re.compile(r"^(/[^:\n]+):(\d+):(\d+):\s+required from", re.M)


def build(mutants, originals, tree, run_build, log, rounds=12):
    """Writes the schema of every file that has mutants into the tree
    (originals: file relative to the tree -> its unmutated text) and calls
    run_build() -> (exit code, output). A compiler error (or a "required
    from" line) whose column lies in one mutant's branch is about that
    mutant; one elsewhere in a switch, about every mutant of the switch.
    Such a mutant is tried once more with the switch choosing between
    values (`plain`: two branches of different types), then taken out of
    the schema; the build is tried again. An error that no switch accounts
    for takes out the mutants of the failing units' sources. Returns the
    numbers the built tree holds and, for each mutant left out, why."""
    by_file = {}
    for mu in mutants:
        by_file.setdefault(mu["file"], []).append(mu)
    left_out, held_by_file, spans_by_file, cols_by_file, plain = {}, {}, {}, {}, set()
    dirty = set(by_file)
    with open(log, "w") as lf:
        for rnd in range(1, rounds + 1):
            for f in sorted(dirty):
                mine = [mu for mu in by_file[f] if mu["number"] not in left_out]
                held, spans, cols = write(os.path.join(tree, f), originals[f], mine, plain)
                for mu in mine:
                    if mu["number"] not in held:
                        left_out[mu["number"]] = "no expression around it that a switch can choose"
                held_by_file[f], spans_by_file[f], cols_by_file[f] = set(held), spans, cols
            lf.write("\n=== schemata: build round %d (%d files rewritten)\n" % (rnd, len(dirty)))
            lf.flush()
            code, output = run_build()
            lf.write(output)
            lf.flush()
            if code == 0:
                return {n for f in held_by_file for n in held_by_file[f]}, left_out
            errs, failed = errors(output, tree)
            dirty, blamed = set(), {}
            for f, ln, col in errs:
                cols = cols_by_file.get(f, {})
                own = [n for n, (l2, lo, hi) in cols.items() if l2 == ln and lo <= col < hi and n not in left_out]
                for n in own or [n for n, (a, b) in spans_by_file.get(f, {}).items() if a <= ln <= b and n not in left_out]:
                    blamed.setdefault(n, (f, ln))
            for n, (f, ln) in sorted(blamed.items()):
                if n in plain:
                    left_out[n] = "the schema did not compile at %s:%d" % (f, ln)
                else:
                    plain.add(n)
                dirty.add(f)
            if not dirty:
                for obj in failed:
                    base = os.path.basename(obj)[:-2] if obj.endswith(".o") else os.path.basename(obj)
                    for f in by_file:
                        if os.path.basename(f) == base and any(mu["number"] not in left_out for mu in by_file[f]):
                            for mu in by_file[f]:
                                left_out.setdefault(mu["number"], "the schema of %s did not compile" % f)
                            dirty.add(f)
            if not dirty:
                raise RuntimeError("the schematized tree does not build and no mutant accounts for it (%s)" % log)
        raise RuntimeError("the schematized tree still does not build after %d rounds (%s)" % (rounds, log))


def cmake_build(bdir, targets):
    """run_build for build(): the targets in a CMake tree, keeping going
    past errors so that one round reports all of them."""
    import subprocess  # noqa: PLC0415

    def run():
        p = subprocess.run(["cmake", "--build", bdir, "-j2", "--target", *targets, "--", "-k", "0"], capture_output=True, text=True)
        return p.returncode, p.stdout + p.stderr
    return run


def restore(tree, originals):
    """Writes the original sources (file -> text, as the run copied them)
    back into the tree."""
    for f, text in originals.items():
        with open(os.path.join(tree, f), "w", encoding="utf-8") as fh:
            fh.write(text)