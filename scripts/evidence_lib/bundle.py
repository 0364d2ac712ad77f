"""The evidence bundle: the verdict, hashes, writing, verification, merging.

A bundle is a folder: evidence.json (everything, validated against
docs/evidence.schema.json), the artefacts it names, index.html, and
manifest.json, which carries the SHA-256 of every other file. Nothing here
runs a tool; scripts/evidence_lib/stages.py does that."""
import copy
import hashlib
import json
import os
import re
import shutil

import jsonschema

from . import gsn, safety, techniques
from . import requirements as rq

SCHEMA = os.path.join(rq.ROOT, "docs", "evidence.schema.json")
SCHEMA_VERSION = 1


class BundleError(Exception):
    pass


# --- the verdict -------------------------------------------------------------

def _item(kind, name, status, detail):
    return {"kind": kind, "name": name, "status": status, "detail": detail}


def judge_requirement(req, ev):
    """Each verification item of one requirement against the bundle's results:
    status pass, fail or missing (nothing in the bundle matches it)."""
    tests = {c["name"]: c["status"] for c in ev.get("tests", {}).get("cases", [])}
    props = ev.get("properties", {}).get("properties", {})
    negs = {n["name"]: n for n in ev.get("properties", {}).get("negative_controls", [])}
    fuzz = ev.get("fuzz", {}).get("targets", {})
    proofs = {o["name"]: o for o in ev.get("proofs", {}).get("obligations", [])}
    items = []
    for kind in ("tests", "negative"):
        for name in req.get(kind, []):
            m = rq.match_tests(name, tests)
            if not m:
                items.append(_item(kind, name, "missing", "no test in this bundle has this name"))
                continue
            bad = sorted(n for n, s in m.items() if s != "pass")
            if bad:
                items.append(_item(kind, name, "fail", "%d of %d did not pass: %s" % (len(bad), len(m), "; ".join(bad))))
            else:
                items.append(_item(kind, name, "pass", "%d test%s passed" % (len(m), "" if len(m) == 1 else "s")))
    for name in req.get("properties", []):
        p = props.get(name)
        if p is None or p.get("cases", 0) == 0:
            items.append(_item("properties", name, "missing", "no case of this property ran in this bundle"))
        elif p.get("failures"):
            items.append(_item("properties", name, "fail", "%d failure(s) in %d cases" % (len(p["failures"]), p["cases"])))
        else:
            items.append(_item("properties", name, "pass", "%d cases, no failure" % p["cases"]))
    for name in req.get("fuzz", []):
        t = fuzz.get(name)
        if t is None or t.get("executions", 0) == 0:
            items.append(_item("fuzz", name, "missing", "this target was not fuzzed in this bundle"))
        elif t.get("findings") or t.get("status") != "pass":
            items.append(_item("fuzz", name, "fail", "%d finding(s); %s" % (len(t.get("findings", [])), t.get("message", ""))))
        else:
            items.append(_item("fuzz", name, "pass", "%d executions, no finding" % t["executions"]))
    for name in req.get("proofs", []):
        o = proofs.get(name)
        if o is None:
            items.append(_item("proofs", name, "missing", "this obligation was not checked in this bundle"))
        elif o.get("result") != o.get("expected"):
            items.append(_item("proofs", name, "fail", "z3 said %s, %s was required" % (o.get("result"), o.get("expected"))))
        else:
            items.append(_item("proofs", name, "pass", "z3: %s" % o["result"]))
    if all(i["status"] == "missing" for i in items):
        verdict = "orphaned"
    elif all(i["status"] == "pass" for i in items):
        verdict = "pass"
    else:
        verdict = "fail"
    return {"id": req["id"], "area": req["area"], "text": req["text"], "contract": req.get("contract", []),
            "proof": req.get("proof", []), "items": items, "verdict": verdict}


def unknown_ids(ev, known):
    """Tests and properties that name a requirement id the requirement set lacks."""
    out = []
    names = [c["name"] for c in ev.get("tests", {}).get("cases", [])]
    names += [p.get("title", k) for k, p in ev.get("properties", {}).get("properties", {}).items()]
    for n in names:
        for rid in rq.ID_RE.findall(n):
            if rid not in known:
                out.append({"test": n, "id": rid})
    return out


def judge_case(ev, reqdata, sdata=None):
    """The assurance case of a judged record (gsn.py), in memory: its summary
    (ev['case']) and the verdict's reasons from it. sdata: the hazards, goals
    and assumptions (docs/safety.toml when None)."""
    try:
        sdata = sdata or safety.load_checked(reqdata)
    except (safety.SafetyError, OSError, ValueError) as e:
        return {"nodes": 0, "goals": 0, "open_goals": 0, "undeveloped_goals": 0, "solutions": 0, "open_solutions": 0,
                "top_open": True, "problems": [str(e)]}, ["assurance case: %s" % e]
    nodes = gsn.build(ev, reqdata, sdata)
    s = gsn.summary(nodes, gsn.check(nodes))
    reasons = ["assurance case: %s" % p for p in s["problems"]]
    if s["top_open"]:
        opened = sorted(i for i, n in nodes.items() if n["kind"] == "solution" and n["open"])
        reasons.append("assurance case: the top goal is open: %d of %d solutions are open (%s%s)" % (
            s["open_solutions"], s["solutions"], ", ".join(opened[:5]), ", ..." if len(opened) > 5 else ""))
    return s, reasons


def judge_techniques(ev, tdata=None):
    """The technique matrix of a judged record at its declared target
    (ev['techniques']['target'], else docs/techniques.toml's): its summary and
    the verdict's reasons, one per highly recommended row that is neither
    provided nor justified."""
    target = (ev.get("techniques") or {}).get("target")
    try:
        tdata = tdata or techniques.load()
    except (techniques.TechniqueError, OSError, ValueError) as e:
        return {"target": target or {"sil": 2, "pl": "d"}, "techniques": 0, "highly_recommended": 0, "provided": 0,
                "justified": 0, "by_alternative": 0, "open": [str(e)]}, ["technique matrix: %s" % e]
    m = techniques.judge(ev, tdata, target)
    t = m["target"]
    return techniques.summary(m), ["technique matrix: %s is highly recommended (SIL %d) or required (PL %s) and is "
                                   "neither provided by a passing item nor justified" % (r, t["sil"], t["pl"])
                                   for r in m["open"]]


def verdict(ev, reqdata, sdata=None, tdata=None, reviewed=None):
    """Recomputes ev['requirements'], ev['unknown_ids'], ev['case'],
    ev['techniques'] and ev['verdict']. reviewed: the reviewed fingerprints
    (docs/reviewed.toml when None); a requirement whose fingerprint is not
    the reviewed one is OUTDATED."""
    reqs = [judge_requirement(r, ev) for r in reqdata["requirement"]]
    try:
        sd = sdata or safety.load()
        old = safety.outdated(reqdata, sd, safety.load_reviewed() if reviewed is None else reviewed)
    except (safety.SafetyError, OSError, ValueError):
        old = {}  # judge_case reports the unreadable trace
    for r in reqs:
        if r["id"] in old:
            r["outdated"] = {"fingerprint": old[r["id"]][0], "reviewed": old[r["id"]][1] or ""}
            r["verdict"] = "outdated"
    known = {r["id"] for r in reqdata["requirement"]}
    unk = unknown_ids(ev, known)
    reasons = []
    for r in reqs:
        if r["verdict"] == "outdated":
            reasons.append("%s is OUTDATED: its text, a goal or a hazard changed since its links were reviewed "
                           "(fingerprint %s, reviewed %s): check them, then scripts/requirements.py --review %s"
                           % (r["id"], r["outdated"]["fingerprint"], r["outdated"]["reviewed"] or "never", r["id"]))
        elif r["verdict"] == "orphaned":
            reasons.append("%s is orphaned: none of its items is in this bundle" % r["id"])
        elif r["verdict"] == "fail":
            bad = [i for i in r["items"] if i["status"] != "pass"]
            reasons.append("%s fails: %s" % (r["id"], "; ".join("%s %r %s" % (i["kind"], i["name"], i["status"]) for i in bad)))
    for u in unk:
        reasons.append("test %r names %s, which is not a requirement" % (u["test"], u["id"]))
    for c in ev.get("tests", {}).get("cases", []):
        if c["status"] == "fail":
            reasons.append("test %r failed" % c["name"])
    for name, s in sorted(ev.get("stages", {}).items()):
        if s["status"] != "pass":
            reasons.append("stage %s: %s: %s" % (name, s["status"], s.get("message", "")))
    for n in ev.get("properties", {}).get("negative_controls", []):
        if not n.get("falsified"):
            reasons.append("negative control %r was not falsified: the check it guards cannot be shown to fail" % n["name"])
    ev["requirements"] = reqs
    ev["unknown_ids"] = unk
    ev["case"], case_reasons = judge_case(ev, reqdata, sdata)
    reasons += case_reasons
    ev["techniques"], technique_reasons = judge_techniques(ev, tdata)
    reasons += technique_reasons
    ev["verdict"] = {"pass": not reasons, "reasons": reasons,
                     "requirements": len(reqs), "passing": sum(r["verdict"] == "pass" for r in reqs)}
    return ev["verdict"]


# --- files and hashes --------------------------------------------------------

def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def bundle_files(out):
    files = []
    for dirpath, _, names in os.walk(out):
        for n in names:
            rel = os.path.relpath(os.path.join(dirpath, n), out)
            if rel != "manifest.json":
                files.append(rel)
    return sorted(files)


def load_schema():
    with open(SCHEMA, encoding="utf-8") as f:
        return json.load(f)


def validate(ev):
    jsonschema.validate(ev, load_schema())


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(obj, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def seal(out, manifest):
    """Writes manifest.json last: the hash of every other file. A bundle
    without it is half-written and fails --verify."""
    manifest = dict(manifest)
    manifest["files"] = {rel: sha256(os.path.join(out, rel)) for rel in bundle_files(out)}
    write_json(os.path.join(out, "manifest.json"), manifest)
    return manifest


def verify(out, reqdata=None):
    """Problems found in a bundle (empty: it verifies): every hash, no file
    added or missing, evidence.json against the schema, and the verdict in it
    is the one its own results give under the requirement set it was judged
    by (its copy requirements.toml; reqdata when the bundle has none)."""
    problems = []
    mpath = os.path.join(out, "manifest.json")
    try:
        with open(mpath, encoding="utf-8") as f:
            manifest = json.load(f)
    except (OSError, ValueError) as e:
        return ["manifest.json: %s (a bundle without it is incomplete)" % e]
    listed = manifest.get("files", {})
    present = set(bundle_files(out))
    for rel in sorted(set(listed) - present):
        problems.append("%s: listed in the manifest but missing" % rel)
    for rel in sorted(present - set(listed)):
        problems.append("%s: not in the manifest" % rel)
    for rel in sorted(set(listed) & present):
        if sha256(os.path.join(out, rel)) != listed[rel]:
            problems.append("%s: SHA-256 differs from the manifest" % rel)
    try:
        with open(os.path.join(out, "evidence.json"), encoding="utf-8") as f:
            ev = json.load(f)
    except (OSError, ValueError) as e:
        problems.append("evidence.json: %s" % e)
        return problems
    try:
        validate(ev)
    except jsonschema.ValidationError as e:
        problems.append("evidence.json does not follow docs/evidence.schema.json: %s at %s"
                        % (e.message, "/".join(str(p) for p in e.absolute_path)))
        return problems
    if manifest.get("commit") != ev.get("commit"):
        problems.append("manifest.json and evidence.json name different commits")
    own = os.path.join(out, "requirements.toml")
    if os.path.exists(own):
        try:
            reqdata = rq.load(own)
        except (rq.RequirementError, ValueError) as e:
            problems.append("requirements.toml: %s" % e)
            return problems
    else:
        problems.append("requirements.toml: missing (the requirement set the bundle was judged by)")
    # The bundle's own copies of what it was judged by (a bundle made before a
    # file existed has none: the repository's is used).
    copies = {}
    for name, load, errors in (("safety.toml", safety.load, (safety.SafetyError, ValueError)),
                               ("reviewed.toml", safety.load_reviewed, (ValueError,)),
                               ("techniques.toml", techniques.load, (techniques.TechniqueError, ValueError))):
        path = os.path.join(out, name)
        if os.path.exists(path):
            try:
                copies[name] = load(path)
            except errors as e:
                problems.append("%s: %s" % (name, e))
                return problems
    sdata, reviewed, tdata = (copies.get(n) for n in ("safety.toml", "reviewed.toml", "techniques.toml"))
    if reqdata is not None:
        again = copy.deepcopy(ev)
        v = verdict(again, reqdata, sdata, tdata, reviewed)
        if v["pass"] != ev["verdict"]["pass"]:
            problems.append("the verdict in evidence.json (%s) is not what its results give (%s)"
                            % (ev["verdict"]["pass"], v["pass"]))
    return problems


# --- merging -----------------------------------------------------------------

def merge(evs):
    """One evidence record from several of the same commit: test statuses
    combined (a failure anywhere is a failure), property cases and fuzz
    executions added, seeds unioned, failures and findings kept, proofs and
    coverage kept per part, timing and machines kept per part."""
    commits = {e["commit"] for e in evs}
    if len(commits) != 1:
        raise BundleError("bundles of different commits cannot be merged: %s" % ", ".join(sorted(commits)))
    out = copy.deepcopy(evs[0])
    out["parts"] = [{"profile": e["profile"], "made": e["made"], "machine": e["machines"][0] if e.get("machines") else {},
                     "seed": e.get("seed")} for e in evs]
    out["machines"] = [m for e in evs for m in e.get("machines", [])]
    out["profile"] = "+".join(sorted({e["profile"] for e in evs}))
    rank = {"pass": 0, "skip": 1, "fail": 2}
    cases = {}
    for e in evs:
        for c in e.get("tests", {}).get("cases", []):
            have = cases.get(c["name"])
            if have is None or rank[c["status"]] > rank[have["status"]]:
                cases[c["name"]] = dict(c)
    # A section only where a part has it: bundles of one stage each (the
    # mutation shards of one run) merge into a bundle of that stage alone.
    present = {k for e in evs for k in e}
    if "tests" in present:
        out["tests"] = summarize_tests(sorted(cases.values(), key=lambda c: c["name"]))
    props = {}
    seeds = set()
    negs = {}
    for e in evs:
        P = e.get("properties", {})
        seeds.update(P.get("seeds", []))
        for k, p in P.get("properties", {}).items():
            q = props.setdefault(k, {"title": p.get("title", k), "engine": p.get("engine", "rapidcheck"), "cases": 0,
                                     "classes": {}, "failures": []})
            q["cases"] += p.get("cases", 0)
            for cl, n in p.get("classes", {}).items():
                q["classes"][cl] = q["classes"].get(cl, 0) + n
            q["failures"] += p.get("failures", [])
        for n in P.get("negative_controls", []):
            have = negs.get(n["name"])
            if have is None or not n.get("falsified"):
                negs[n["name"]] = dict(n)
    if "properties" in present:
        out["properties"] = {"seeds": sorted(seeds), "properties": props,
                             "negative_controls": sorted(negs.values(), key=lambda n: n["name"])}
    targets = {}
    for e in evs:
        for k, t in e.get("fuzz", {}).get("targets", {}).items():
            q = targets.setdefault(k, {"executions": 0, "seconds": 0.0, "corpus": 0, "coverage": 0, "features": 0,
                                       "findings": [], "status": "pass", "message": ""})
            q["executions"] += t.get("executions", 0)
            q["seconds"] += t.get("seconds", 0.0)
            for f in ("corpus", "coverage", "features"):
                q[f] = max(q[f], t.get(f, 0))
            q["findings"] += t.get("findings", [])
            if t.get("status") != "pass":
                q["status"] = t.get("status", "fail")
                q["message"] = (q["message"] + " " + t.get("message", "")).strip()
            q["exec_per_s"] = q["executions"] / q["seconds"] if q["seconds"] else 0.0
    if "fuzz" in present:
        out["fuzz"] = {"targets": targets}
    obls = {}
    for e in evs:
        for o in e.get("proofs", {}).get("obligations", []):
            have = obls.get(o["name"])
            if have is None or o.get("result") != o.get("expected"):
                obls[o["name"]] = dict(o)
    if "proofs" in present:
        out["proofs"] = dict(next(e["proofs"] for e in evs if "proofs" in e), obligations=sorted(obls.values(), key=lambda o: o["name"]))
    out["timing"] = {"per_machine": [t for e in evs for t in (e["timing"].get("per_machine") or [e["timing"]])
                                     if e.get("timing")]} if any(e.get("timing") for e in evs) else {}
    stages = {}
    for i, e in enumerate(evs):
        for k, s in e.get("stages", {}).items():
            stages["%s#%d" % (k, i + 1)] = s
    out["stages"] = stages
    muts = {}
    for e in evs:
        for m in e.get("mutation", {}).get("mutants", []):
            have = muts.get(m["id"])
            if have is None or m["status"] == "killed":
                muts[m["id"]] = m
    if muts:
        out["mutation"] = merge_mutation([e["mutation"] for e in evs if e.get("mutation")])
        out["mutation"].update(mutation_summary(sorted(muts.values(), key=lambda m: m["id"])))
        out["mutation"]["survivors"] = sorted(m["id"] for m in muts.values() if m["status"] == "survived")
        out["mutation"]["engines"] = {k: sum(m.get("engine") == k for m in muts.values()) for k in ("schemata", "classic", "none")}
    return out


SHARD_TEXT = re.compile(r"shard (\d+)/(\d+)")


def shard_of(mut):
    """(I, N) of a mutation record's shard, 0 <= I < N: its `shard` field,
    or for a record without the field, its selection text ("shard I/N");
    None for a sample or a list of named mutants."""
    if mut.get("shard"):
        return tuple(mut["shard"])
    mt = SHARD_TEXT.search(mut.get("selection", ""))
    if mt:
        return int(mt.group(1)), int(mt.group(2))
    return (0, 1) if mut.get("selection", "").startswith("all ") else None


def merge_mutation(muts):
    """The mutation record of merged bundles: one source (their mutants are
    the same only if the core's sources are), the parts' selections kept,
    their not-run counts added, and whether the shards together are a whole
    run (every shard I of one N, of one file selection)."""
    sources = {m.get("source_sha256") for m in muts}
    if len(sources) != 1:
        raise BundleError("mutation runs of different core sources cannot be merged (source_sha256 %s)"
                          % ", ".join(sorted(str(s) for s in sources)))
    out = copy.deepcopy(muts[0])
    shards = [shard_of(m) for m in muts]
    out["parts"] = [{"selection": m.get("selection", ""), "shard": list(s) if s else None, "not_run": m.get("not_run", 0),
                     "chosen": m.get("chosen")} for m, s in zip(muts, shards)]
    out["not_run"] = sum(m.get("not_run", 0) for m in muts)
    if any(m.get("carried") for m in muts):  # kills carried from stopped runs (--mutation-resume)
        out["carried"] = {"mutants": sum(m.get("carried", {}).get("mutants", 0) for m in muts),
                          "commits": sorted({c for m in muts for c in m.get("carried", {}).get("commits", [])})}
    if all(isinstance(m.get("chosen"), int) for m in muts):
        out["chosen"] = sum(m["chosen"] for m in muts)  # the mutants the parts set out to run, together
    ns = {s[1] for s in shards if s}
    files = {m.get("files", "") or "" for m in muts}
    whole = None not in shards and len(ns) == 1 and sorted(s[0] for s in shards) == list(range(ns.pop())) \
        and len(files) == 1
    out["shards_complete"] = bool(whole) and out["not_run"] == 0
    out["selection"] = "merged from %d runs: %s" % (len(muts), "; ".join(m.get("selection", "") for m in muts))
    return out


def summarize_tests(cases):
    return {"cases": cases, "total": len(cases), "passed": sum(c["status"] == "pass" for c in cases),
            "failed": sum(c["status"] == "fail" for c in cases), "skipped": sum(c["status"] == "skip" for c in cases)}


def mutation_summary(mutants):
    count = lambda s: sum(m["status"] == s for m in mutants)
    killed, survived, equivalent = count("killed"), count("survived"), count("equivalent")
    scored = killed + survived
    return {"mutants": mutants, "killed": killed, "survived": survived, "equivalent": equivalent,
            "stillborn": count("stillborn"), "timeout": count("timeout"),
            "score": (killed / scored) if scored else 0.0}


def copy_tree(src, dst):
    shutil.copytree(src, dst, dirs_exist_ok=True, ignore=shutil.ignore_patterns("manifest.json"))
