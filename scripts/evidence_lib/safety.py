"""Hazards, safety goals and assumptions (docs/safety.toml), and their trace
to the requirements (docs/requirements.toml, each requirement's `goals`).

check() refuses a trace with a gap: a requirement without a goal, a goal
without a hazard, a hazard no goal answers, a reference to an id that is not
declared, an assumption without an owner or a carrier, an assumption no goal
rests on. The generated requirements page shows the trace both ways, and
every bundle builds its assurance case from it (gsn.py)."""
import hashlib
import json
import os
import re
import tomllib

# The repository (not requirements.ROOT: requirements imports this module).
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOML = os.path.join(ROOT, "docs", "safety.toml")
REVIEWED = os.path.join(ROOT, "docs", "reviewed.toml")
KINDS = {"hazard": r"HZ-\d+", "goal": r"SG-\d+", "assumption": r"AS-\d+"}


class SafetyError(Exception):
    pass


def load(path=TOML):
    with open(path, "rb") as f:
        data = tomllib.load(f)
    for kind, rx in KINDS.items():
        seen = set()
        for x in data.get(kind, []):
            xid = x.get("id", "")
            if not re.fullmatch(rx, xid):
                raise SafetyError("%s: %s id %r is not %s" % (path, kind, xid, rx.replace(r"\d+", "<n>")))
            if xid in seen:
                raise SafetyError("%s: %s %s is listed twice" % (path, kind, xid))
            seen.add(xid)
            if not x.get("text"):
                raise SafetyError("%s: %s has no text" % (path, xid))
    return data


def check(sdata, reqdata, path=TOML):
    """The trace's gaps, as messages (empty: the trace is whole)."""
    problems = []
    hazards = {h["id"] for h in sdata.get("hazard", [])}
    goals = {g["id"]: g for g in sdata.get("goal", [])}
    assumptions = {a["id"]: a for a in sdata.get("assumption", [])}
    if not hazards:
        problems.append("%s declares no hazard" % path)
    answered, rested = set(), set()
    for g in goals.values():
        hs = g.get("hazards", [])
        if not hs:
            problems.append("%s answers no hazard" % g["id"])
        for h in hs:
            if h not in hazards:
                problems.append("%s answers %s, which no [[hazard]] declares" % (g["id"], h))
            answered.add(h)
        for a in g.get("assumptions", []):
            if a not in assumptions:
                problems.append("%s rests on %s, which no [[assumption]] declares" % (g["id"], a))
            rested.add(a)
        if not isinstance(g.get("undeveloped", []), list):
            problems.append("%s: undeveloped must be a list of sub-claims" % g["id"])
    for h in sorted(hazards - answered):
        problems.append("%s is answered by no safety goal" % h)
    for a in assumptions.values():
        for k in ("owner", "carried_by"):
            if not a.get(k):
                problems.append("%s has no %s" % (a["id"], k))
        if a["id"] not in rested:
            problems.append("%s is an assumption no safety goal rests on" % a["id"])
    refined = set()
    for r in reqdata.get("requirement", []):
        gs = r.get("goals", [])
        if not gs:
            problems.append("%s traces to no safety goal (give it goals = [...])" % r["id"])
        for g in gs:
            if g not in goals:
                problems.append("%s names goal %s, which docs/safety.toml does not declare" % (r["id"], g))
            refined.add(g)
    for g in goals.values():
        if g["id"] not in refined and not g.get("undeveloped"):
            problems.append("%s is refined by no requirement and not marked undeveloped" % g["id"])
    return problems


def load_checked(reqdata, path=TOML):
    data = load(path)
    problems = check(data, reqdata, path)
    if problems:
        raise SafetyError("the safety trace has gaps: " + "; ".join(problems))
    return data


def trace(sdata, reqdata):
    """The trace both ways, for the page: per hazard its goals; per goal its
    hazards, assumptions and requirements; per requirement its goals and
    hazards (through them)."""
    goals = {g["id"]: g for g in sdata.get("goal", [])}
    by_goal = {g: [] for g in goals}
    for r in reqdata["requirement"]:
        for g in r.get("goals", []):
            by_goal.setdefault(g, []).append(r["id"])
    hazards = []
    for h in sdata.get("hazard", []):
        hazards.append(dict(h, goals=[g for g in goals if h["id"] in goals[g].get("hazards", [])]))
    goal_rows = [dict(g, requirements=by_goal.get(g["id"], [])) for g in sdata.get("goal", [])]
    upward = {r["id"]: sorted({h for g in r.get("goals", []) for h in goals.get(g, {}).get("hazards", [])},
                              key=lambda x: int(x.split("-")[1]))
              for r in reqdata["requirement"]}
    assumptions = [dict(a, goals=[g for g in goals if a["id"] in goals[g].get("assumptions", [])])
                   for a in sdata.get("assumption", [])]
    return {"hazards": hazards, "goals": goal_rows, "assumptions": assumptions, "upward": upward}


# --- change impact -------------------------------------------------------------

def fingerprint(req, sdata):
    """A requirement's fingerprint: its id and text, and the id, text and
    hazards of each goal it refines with those hazards' texts. A change to
    any of them changes it (16 hex digits of SHA-256)."""
    goals = {g["id"]: g for g in sdata.get("goal", [])}
    hazards = {h["id"]: h for h in sdata.get("hazard", [])}
    gs = sorted(req.get("goals", []))
    hs = sorted({h for g in gs for h in goals.get(g, {}).get("hazards", [])})
    parts = {"requirement": [req["id"], req["text"]],
             "goals": [[g, goals.get(g, {}).get("text", ""), sorted(goals.get(g, {}).get("hazards", []))] for g in gs],
             "hazards": [[h, hazards.get(h, {}).get("text", "")] for h in hs]}
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:16]


def load_reviewed(path=REVIEWED):
    """The reviewed fingerprints: {requirement id: fingerprint}."""
    if not os.path.exists(path):
        return {}
    with open(path, "rb") as f:
        return dict(tomllib.load(f).get("reviewed", {}))


def outdated(reqdata, sdata, reviewed):
    """{id: (current, reviewed or None)} for every requirement whose
    fingerprint is not the reviewed one: its verification links are OUTDATED."""
    out = {}
    for r in reqdata.get("requirement", []):
        fp = fingerprint(r, sdata)
        if reviewed.get(r["id"]) != fp:
            out[r["id"]] = (fp, reviewed.get(r["id"]))
    return out


def write_reviewed(reqdata, sdata, ids, path=REVIEWED):
    """Records the current fingerprints of `ids` (all when None) as reviewed,
    keeping the others; returns the ids recorded."""
    have = load_reviewed(path)
    known = {r["id"]: r for r in reqdata["requirement"]}
    chosen = list(known) if ids is None else ids
    for rid in chosen:
        if rid not in known:
            raise SafetyError("%s is not a requirement" % rid)
        have[rid] = fingerprint(known[rid], sdata)
    have = {k: v for k, v in have.items() if k in known}
    lines = ["# The reviewed fingerprints of the requirements (scripts/evidence_lib/safety.py).",
             "#",
             "# A requirement's fingerprint covers its text and the text of its goals and",
             "# their hazards (docs/safety.toml). When one changes, the requirement's",
             "# verification links are OUTDATED and every bundle's verdict fails, until a",
             "# person has checked that its tests, properties, fuzz targets and proofs still",
             "# verify what it now says, and recorded that with",
             "#   /usr/bin/python3 scripts/requirements.py --review REQ-ID [REQ-ID ...]",
             "", "[reviewed]"]
    lines += ['"%s" = "%s"' % (k, have[k]) for k in sorted(have, key=lambda x: (x.split("-")[1], int(x.split("-")[2])))]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    return chosen
