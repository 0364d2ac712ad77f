"""The requirement set (docs/requirements.toml): loading, checking, matching
verification items against a bundle's results, and the generated page
docs/requirements.md."""
import os
import re
import tomllib

import jinja2

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOML = os.path.join(ROOT, "docs", "requirements.toml")
PAGE = os.path.join(ROOT, "docs", "requirements.md")
ID_RE = re.compile(r"\bREQ-[A-Z]+-\d+\b")
ITEM_KINDS = ("tests", "properties", "fuzz", "proofs", "negative")


class RequirementError(Exception):
    pass


def load(path=TOML):
    with open(path, "rb") as f:
        data = tomllib.load(f)
    reqs = data.get("requirement", [])
    areas = [a["name"] for a in data.get("area", [])]
    seen = set()
    for r in reqs:
        rid = r.get("id", "")
        if not re.fullmatch(r"REQ-[A-Z]+-\d+", rid):
            raise RequirementError("%s: requirement id %r is not REQ-<AREA>-<n>" % (path, rid))
        if rid in seen:
            raise RequirementError("%s: requirement %s is listed twice" % (path, rid))
        seen.add(rid)
        if r.get("area") not in areas:
            raise RequirementError("%s: %s names area %r, which no [[area]] declares" % (path, rid, r.get("area")))
        if not r.get("text"):
            raise RequirementError("%s: %s has no text" % (path, rid))
        for k in ITEM_KINDS:
            v = r.get(k, [])
            if not isinstance(v, list) or not all(isinstance(x, str) and x for x in v):
                raise RequirementError("%s: %s: %s must be a list of names" % (path, rid, k))
        if not any(r.get(k) for k in ITEM_KINDS if k != "negative"):
            raise RequirementError("%s: %s has no verification item" % (path, rid))
    return data


def load_or_report(prog):
    """load() for a command line: None after printing the error as `prog: ...`."""
    try:
        return load()
    except (RequirementError, OSError, ValueError) as e:
        import sys
        print("%s: %s" % (prog, e), file=sys.stderr)
        return None


def pattern(name):
    """A test-name pattern: '*' matches any text, everything else is literal."""
    return re.compile("^" + ".*".join(re.escape(p) for p in name.split("*")) + "$", re.S)


def match_tests(name, results):
    """The test results (name -> status) that a pattern names."""
    rx = pattern(name)
    return {n: s for n, s in results.items() if rx.match(n)}


def render(data):
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(os.path.join(ROOT, "scripts", "evidence_lib")),
                             autoescape=False, keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)
    tmpl = env.get_template("requirements.md.j2")
    areas = []
    for a in data.get("area", []):
        rs = [r for r in data["requirement"] if r["area"] == a["name"]]
        if rs:
            areas.append(dict(a, requirements=rs))
    from . import safety  # the trace both ways (docs/safety.toml)
    sdata = safety.load_checked(data)
    return tmpl.render(areas=areas, notes=data.get("note", []), count=len(data["requirement"]),
                       trace=safety.trace(sdata, data))


def check_page(data=None):
    """None when docs/requirements.md is what the TOML generates, else a message."""
    data = data or load()
    want = render(data)
    try:
        with open(PAGE, encoding="utf-8") as f:
            have = f.read()
    except OSError as e:
        return "docs/requirements.md cannot be read: %s" % e
    if have != want:
        return ("docs/requirements.md is stale: it is not what docs/requirements.toml generates; "
                "run /usr/bin/python3 scripts/requirements.py --write")
    return None
