"""Full mutation runs kept with the source: docs/mutation-runs/*.json.

A full-profile mutation run takes hours, so no per-commit bundle repeats it.
Its merged bundle is reduced to a record (record(), written by
`scripts/evidence.py --record-run DIR`): the commit, the SHA-256 of every
file whose mutants it judged, and each mutant's status. Survivors judged
again later (`--mutant ID` bundles, `--rejudged DIR`) are kept in the
record with the commit they were judged on.

judge() reads the records against the current source: a file counts only
while its SHA-256 is the one a record judged (the newest such record, so
that a later run of one changed file supersedes the older run for that file
alone). The result is pass when every file of the scope with mutants is
covered by a record, the run's score over the non-equivalent mutants is at
least the goal, and every survivor is disposed of: killed when judged
again, or argued equivalent in docs/mutation-equivalent.toml. It is stale
when a file changed since its record, and fail when the score or a
disposition is missing. The assurance case puts it under the wrong-model
hazard (gsn.py) and every bundle copies it into evidence.json."""
import glob
import hashlib
import json
import os
import re
import subprocess

from . import mutation

RUNS = os.path.join(mutation.ROOT, "docs", "mutation-runs")
GOAL = 0.95
# The scopes the case argues: the file formats (a misread scene is a wrong model).
SCOPES = {"file formats": r"src/io/|include/octoguard/io/"}


class RecordError(Exception):
    pass


def _sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def record(ev, rejudged=(), root=mutation.ROOT):
    """The record of a full run's merged bundle (its evidence.json as ev),
    with the survivors' later verdicts from the --mutant bundles in
    rejudged (their evidence.json records)."""
    mut = ev.get("mutation") or {}
    if ev.get("profile", "").split("+")[0] != "full" or not mut.get("mutants"):
        raise RecordError("not a full-profile mutation bundle")
    if mut.get("not_run"):
        raise RecordError("%d mutants of the run were not run: a record needs the whole run" % mut["not_run"])
    if mut.get("shard") and not mut.get("shards_complete", mut["shard"][1] == 1):
        raise RecordError("the bundle holds shard %s, not the merged run (scripts/evidence.py --merge)" % mut["shard"])
    if ev.get("dirty"):
        raise RecordError("the run was made on a dirty tree")
    files = sorted({m["file"] for m in mut["mutants"]})
    # A kill carried from a stopped run (--mutation-resume) names the commit
    # it was judged on: the file was byte for byte the same there.
    mutants = [dict({"id": m["id"], "status": m["status"], "killed_by": m.get("killed_by", "")},
                    **({"carried_from": m["carried_from"]["commit"]} if m.get("carried_from") else {}))
               for m in sorted(mut["mutants"], key=lambda m: m["id"])]
    survivors = {m["id"] for m in mutants if m["status"] == "survived"}
    later = []
    for r in rejudged:
        for m in (r.get("mutation") or {}).get("mutants", []):
            if m["id"] in survivors:
                later.append({"id": m["id"], "status": m["status"], "killed_by": m.get("killed_by", ""),
                              "commit": r.get("commit", ""), "dirty": bool(r.get("dirty"))})
    return {"commit": ev["commit"], "made": ev.get("made", ""), "files": mut.get("files", ""),
            "selection": mut.get("selection", ""), "population": mut.get("population", len(mutants)),
            "source_sha256": mut.get("source_sha256", ""), "parts": [x.get("selection", "") for x in mut.get("parts", [])],
            "sources": {f: _git_sha(root, ev["commit"], f) for f in files},
            "carried": mut.get("carried", {"mutants": 0, "commits": []}),
            "mutants": mutants, "rejudged": sorted(later, key=lambda x: x["id"])}


def _git_sha(root, commit, f):
    """The SHA-256 of file f as committed in commit (the record judges the run's
    source, not the work tree's)."""
    p = subprocess.run(["git", "-C", root, "show", "%s:%s" % (commit, f)], capture_output=True)
    if p.returncode != 0:
        raise RecordError("%s is not in commit %s: %s" % (f, commit[:12], p.stderr.decode().strip()))
    return hashlib.sha256(p.stdout).hexdigest()


def load(runs=RUNS):
    out = []
    for path in sorted(glob.glob(os.path.join(runs, "*.json"))):
        with open(path, encoding="utf-8") as f:
            r = json.load(f)
        r["name"] = os.path.splitext(os.path.basename(path))[0]
        out.append(r)
    return out


def judge(records, scope="file formats", root=mutation.ROOT, mutants=None, eq=None):
    """The scope's full-run evidence on the current source: a summary with
    status pass, stale or fail (or missing: no record at all)."""
    rx = re.compile(SCOPES[scope])
    ms = mutants if mutants is not None else mutation.all_mutants()
    current = [m for m in ms if rx.search(m["file"])]
    files = sorted({m["file"] for m in current})
    eq = mutation.equivalents(current) if eq is None else eq
    by_file, stale = {}, []
    for f in files:
        sha = _sha(os.path.join(root, f))
        mine = [r for r in records if r.get("sources", {}).get(f) == sha]
        if mine:
            by_file[f] = max(mine, key=lambda r: r.get("made", ""))
        else:
            stale.append(f)
    counts = {k: 0 for k in ("killed", "survived", "equivalent", "stillborn", "timeout")}
    survivors, disposed, undisposed = [], [], []
    for f, r in sorted(by_file.items()):
        later = {x["id"]: x for x in r.get("rejudged", [])}
        for m in r["mutants"]:
            if m["id"].split(":")[0] != f:
                continue
            counts[m["status"]] = counts.get(m["status"], 0) + 1
            if m["status"] != "survived":
                continue
            survivors.append(m["id"])
            x = later.get(m["id"])
            if m["id"] in eq:
                disposed.append({"id": m["id"], "how": "argued equivalent in docs/mutation-equivalent.toml"})
            elif x and x["status"] == "killed" and not x.get("dirty"):
                disposed.append({"id": m["id"], "how": "killed on %s by %s" % (x["commit"][:12], x["killed_by"])})
            else:
                undisposed.append(m["id"])
    # The goal's score, as for the kernel's run: killed over the mutants not
    # argued equivalent (before the run, so not run, or after it, a survivor).
    argued_after = sum(1 for d in disposed if d["how"].startswith("argued"))
    scored = counts["killed"] + counts["survived"] - argued_after
    score = counts["killed"] / scored if scored else 0.0
    run_score = counts["killed"] / (counts["killed"] + counts["survived"]) if counts["killed"] + counts["survived"] else 0.0
    runs = sorted({r["name"] + "@" + r["commit"][:12] for r in by_file.values()})
    summary = {"scope": scope, "files_regex": SCOPES[scope], "files": len(files), "population": len(current),
               "runs": runs, "stale_files": stale, "score": round(score, 6), "run_score": round(run_score, 6), "goal": GOAL,
               "argued_after_run": argued_after, **counts,
               "survivors": len(survivors), "disposed": disposed, "undisposed": undisposed}
    if not records:
        summary.update(status="missing", detail="no full mutation run of the %s is recorded in docs/mutation-runs" % scope)
    elif stale:
        summary.update(status="stale", detail="%d of %d files changed since their full run (%s%s): judge them again and "
                       "record the run" % (len(stale), len(files), ", ".join(stale[:4]), ", ..." if len(stale) > 4 else ""))
    elif score < GOAL:
        summary.update(status="fail", detail="%d of %d non-equivalent mutants killed (%.1f %%), below the goal of %.0f %%"
                       % (counts["killed"], scored, 100 * score, 100 * GOAL))
    elif undisposed:
        summary.update(status="fail", detail="%d survivors neither killed when judged again nor argued equivalent (%s%s)"
                       % (len(undisposed), ", ".join(undisposed[:3]), ", ..." if len(undisposed) > 3 else ""))
    else:
        summary.update(status="pass", detail="%s: %d of %d non-equivalent mutants killed (%.1f %%, goal %.0f %%); each "
                       "of the %d survivors killed when judged again or argued equivalent"
                       % (", ".join(runs), counts["killed"], scored, 100 * score, 100 * GOAL, len(survivors)))
    return summary
