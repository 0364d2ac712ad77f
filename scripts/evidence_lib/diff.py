"""Two bundles compared (scripts/evidence.py --diff A B): the verdicts, each
requirement's status, coverage, MC/DC, the mutation score, the timing, the
tests added, lost or newly failing, the assurance case and the technique
matrix. The summary is Markdown, fit for a pull-request comment."""
import json
import os

from . import gsn


def load(d):
    with open(os.path.join(d, "evidence.json"), encoding="utf-8") as f:
        return json.load(f)


def _pct(x):
    return None if x is None else round(float(x), 2)


def _metrics(ev):
    cov = ev.get("coverage", {}) or {}
    src = cov.get("source", {}) or {}
    mc = cov.get("mcdc", {}) or {}
    mut = ev.get("mutation", {}) or {}
    return {"line %": _pct((src.get("line") or {}).get("percent")),
            "branch %": _pct((src.get("branch") or {}).get("percent")),
            "MC/DC decisions %": _pct((mc.get("decisions") or {}).get("percent")),
            "mutation score": _pct(mut.get("score") * 100 if isinstance(mut.get("score"), (int, float)) else None),
            "mutants killed": mut.get("killed"), "mutants survived": mut.get("survived"),
            **{"full mutation run of the %s" % k: "%s %s" % (r.get("status"), "%.2f %%" % (100 * r["score"]) if isinstance(
                r.get("score"), (int, float)) else "") for k, r in (ev.get("mutation_records") or {}).items()},
            "tests": len(ev.get("tests", {}).get("cases", [])),
            "open solutions": (ev.get("case") or {}).get("open_solutions"),
            "open techniques": len((ev.get("techniques") or {}).get("open", []))
            if (ev.get("techniques") or {}).get("techniques") is not None else None}


def _timing(ev):
    out = {}
    t = ev.get("timing") or {}
    for part in t.get("per_machine") or ([t] if t else []):
        for tb in part.get("tables", []):
            if tb.get("heading") != gsn.TIMING_HEADING:
                continue
            cols = tb["columns"]
            w = cols.index("measured worst us") if "measured worst us" in cols else None
            p = cols.index("predicted, per cycle us") if "predicted, per cycle us" in cols else None
            for row in tb["rows"]:
                out[row[0]] = (row[w] if w is not None else "", row[p] if p is not None else "")
    return out


def compare(a, b):
    """The differences of two evidence records, as data."""
    ra = {r["id"]: r["verdict"] for r in a.get("requirements", [])}
    rb = {r["id"]: r["verdict"] for r in b.get("requirements", [])}
    ta = {c["name"]: c["status"] for c in a.get("tests", {}).get("cases", [])}
    tb = {c["name"]: c["status"] for c in b.get("tests", {}).get("cases", [])}
    ma, mb = _metrics(a), _metrics(b)
    tia, tib = _timing(a), _timing(b)
    return {
        "commits": [a.get("commit", "?"), b.get("commit", "?")],
        "verdicts": [a.get("verdict", {}).get("pass"), b.get("verdict", {}).get("pass")],
        "requirements_changed": sorted((k, ra.get(k, "absent"), rb.get(k, "absent"))
                                       for k in set(ra) | set(rb) if ra.get(k) != rb.get(k)),
        "tests_added": sorted(set(tb) - set(ta)),
        "tests_lost": sorted(set(ta) - set(tb)),
        "tests_newly_failing": sorted(k for k in set(ta) & set(tb) if ta[k] == "pass" and tb[k] != "pass"),
        "tests_newly_passing": sorted(k for k in set(ta) & set(tb) if ta[k] != "pass" and tb[k] == "pass"),
        "metrics": [(k, ma[k], mb[k]) for k in ma if ma[k] != mb[k]],
        "timing": sorted((k, tia.get(k, ("", ""))[0], tib.get(k, ("", ""))[0], tib.get(k, ("", ""))[1])
                         for k in set(tia) | set(tib) if tia.get(k) != tib.get(k)),
        "reasons_new": [x for x in b.get("verdict", {}).get("reasons", []) if x not in a.get("verdict", {}).get("reasons", [])],
    }


def markdown(d, limit=30):
    def short(c):
        return (c or "?")[:12]

    def verdict(v):
        return "PASS" if v else "FAIL"

    lines = ["### Evidence: %s (%s) against %s (%s)" % (short(d["commits"][1]), verdict(d["verdicts"][1]),
                                                       short(d["commits"][0]), verdict(d["verdicts"][0])), ""]
    lines.append("%d requirement%s changed status; tests: %d added, %d lost, %d newly failing, %d newly passing; "
                 "%d measure%s changed; %d timing row%s changed." % (
                     len(d["requirements_changed"]), "" if len(d["requirements_changed"]) == 1 else "s",
                     len(d["tests_added"]), len(d["tests_lost"]), len(d["tests_newly_failing"]),
                     len(d["tests_newly_passing"]), len(d["metrics"]), "" if len(d["metrics"]) == 1 else "s",
                     len(d["timing"]), "" if len(d["timing"]) == 1 else "s"))

    def section(title, rows, head=None):
        if not rows:
            return
        lines.extend(["", "**%s**" % title, ""])
        if head:
            lines.append("| " + " | ".join(head) + " |")
            lines.append("|" + "---|" * len(head))
        for r in rows[:limit]:
            lines.append(("| " + " | ".join("%s" % ("-" if x is None else x) for x in r) + " |") if head else "- %s" % r)
        if len(rows) > limit:
            lines.append("- ... and %d more" % (len(rows) - limit))

    section("Requirements", d["requirements_changed"], ["requirement", "before", "after"])
    section("Measures", d["metrics"], ["measure", "before", "after"])
    section("Timing: measured worst cycle (us)", d["timing"], ["workload", "before", "after", "predicted (after)"])
    section("Tests newly failing", ["`%s`" % t for t in d["tests_newly_failing"]])
    section("Tests lost", ["`%s`" % t for t in d["tests_lost"]])
    section("Tests added", ["`%s`" % t for t in d["tests_added"]])
    section("Tests newly passing", ["`%s`" % t for t in d["tests_newly_passing"]])
    section("New reasons the verdict gives", d["reasons_new"])
    return "\n".join(lines) + "\n"
