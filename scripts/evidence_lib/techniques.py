"""The technique matrix (docs/techniques.toml): for a declared target (SIL of
IEC 61508-3, PL of ISO 13849-1), each technique's recommendation level and
what provides it in one bundle: an item that passed, or a written
justification. A highly recommended (or, for ISO 13849-1, required) row with
neither is open and fails the verdict; one provided alternative (13a of 13a,
13b, 13c) provides its group."""
import html as htmlmod
import os
import re
import tomllib

from . import requirements as rq

TOML = os.path.join(rq.ROOT, "docs", "techniques.toml")
LEVELS = ("HR", "R", "-", "NR")
PLS = "abcde"


class TechniqueError(Exception):
    pass


def load(path=TOML):
    with open(path, "rb") as f:
        data = tomllib.load(f)
    tables = {t["id"] for t in data.get("table", [])}
    t = data.get("target", {})
    if t.get("sil") not in (1, 2, 3, 4) or t.get("pl") not in tuple(PLS):
        raise TechniqueError("%s: [target] needs sil 1..4 and pl a..e" % path)
    for k, row in enumerate(data.get("technique", []), 1):
        where = "%s: technique %d (%s %s)" % (path, k, row.get("table"), row.get("ref"))
        if row.get("table") not in tables:
            raise TechniqueError("%s names a table no [[table]] declares" % where)
        if not row.get("name") or not row.get("ref"):
            raise TechniqueError("%s needs ref and name" % where)
        if row["table"] == "ISO 13849-1":
            if len(row.get("pl_levels", [])) != 5 or any(x not in ("required", "-") for x in row["pl_levels"]):
                raise TechniqueError("%s: pl_levels must be 5 of required or -" % where)
        elif len(row.get("levels", [])) != 4 or any(x not in LEVELS for x in row["levels"]):
            raise TechniqueError("%s: levels must be 4 of HR, R, -, NR" % where)
        for p in row.get("provided_by", []):
            if not re.fullmatch(r"(stage|req|test|doc):.+", p):
                raise TechniqueError("%s: provided_by %r is not stage:, req:, test: or doc:" % (where, p))
    return data


def _provision(p, ev, tests):
    kind, _, name = p.partition(":")
    if kind == "stage":  # a merged bundle keeps each part's stage as NAME#k
        sts = [v for k, v in ev.get("stages", {}).items() if k == name or k.startswith(name + "#")]
        if not sts:
            return "missing", "no %s stage in this bundle" % name
        bad = [v.get("status") for v in sts if v.get("status") != "pass"]
        return ("fail", "stage %s: %s" % (name, ", ".join(bad))) if bad else ("pass", "stage %s: pass" % name)
    if kind == "req":
        r = next((r for r in ev.get("requirements", []) if r["id"] == name), None)
        return ("missing", "%s is not a requirement" % name) if r is None else (
            "pass" if r["verdict"] == "pass" else "fail", "%s: %s" % (name, r["verdict"]))
    if kind == "test":
        m = rq.match_tests(name, tests)
        if not m:
            return "missing", "no test in this bundle has this name"
        bad = [n for n, s in m.items() if s != "pass"]
        return ("fail", "%d of %d did not pass" % (len(bad), len(m))) if bad else ("pass", "%d passed" % len(m))
    return ("pass", "in the tree") if os.path.exists(os.path.join(rq.ROOT, name)) else ("missing", "not in the tree")


def judge(ev, tdata, target=None):
    """The matrix for a judged record: {target, rows, counts, open}."""
    target = dict(target or tdata["target"])
    sil, pl = target["sil"], target["pl"]
    tests = {c["name"]: c["status"] for c in ev.get("tests", {}).get("cases", [])}
    names = {t["id"]: t["name"] for t in tdata.get("table", [])}
    rows = []
    for row in tdata.get("technique", []):
        iso = row["table"] == "ISO 13849-1"
        level = row["pl_levels"][PLS.index(pl)] if iso else row["levels"][sil - 1]
        items = [dict(zip(("item", "status", "detail"), (p,) + _provision(p, ev, tests))) for p in row.get("provided_by", [])]
        if any(i["status"] == "pass" for i in items):
            status = "provided"
        elif row.get("justification"):
            status = "justified"
        else:
            status = "open"
        rows.append({"table": row["table"], "table_name": names.get(row["table"], ""), "ref": row["ref"],
                     "name": row["name"], "level": level, "items": items, "justification": row.get("justification", ""),
                     "status": status})
    # Alternatives: 13a, 13b, 13c of one table; one provided member provides the group.
    groups = {}
    for r in rows:
        m = re.fullmatch(r"(\d+)([a-z])", r["ref"])
        if m and r["table"] != "ISO 13849-1":
            groups.setdefault((r["table"], m.group(1)), []).append(r)
    for members in groups.values():
        if len(members) > 1 and any(r["status"] == "provided" for r in members):
            for r in members:
                if r["status"] == "open":
                    r["status"] = "by an alternative"
    demanding = [r for r in rows if r["level"] in ("HR", "required")]
    open_rows = ["%s %s %s" % (r["table"], r["ref"], r["name"]) for r in demanding if r["status"] == "open"]
    return {"target": target, "rows": rows, "techniques": len(rows), "highly_recommended": len(demanding),
            "provided": sum(r["status"] == "provided" for r in demanding),
            "justified": sum(r["status"] == "justified" for r in demanding),
            "by_alternative": sum(r["status"] == "by an alternative" for r in demanding), "open": open_rows}


def summary(m):
    return {k: m[k] for k in ("target", "techniques", "highly_recommended", "provided", "justified", "by_alternative",
                              "open")}


def page(m, ev):
    e = htmlmod.escape
    out, last = [], None
    for r in m["rows"]:
        if r["table"] != last:
            if last is not None:
                out.append("</table>")
            out.append("<h2>%s %s</h2><table><tr><th>ref</th><th>technique</th><th>level at the target</th>"
                       "<th>status</th><th>provided by</th><th>justification</th></tr>" % (e(r["table"]), e(r["table_name"])))
            last = r["table"]
        items = "<br>".join("%s: %s (%s)" % (e(i["item"]), e(i["status"]), e(i["detail"])) for i in r["items"]) or "-"
        demanding = r["level"] in ("HR", "required")
        out.append('<tr class="tech %s"><td>%s</td><td>%s</td><td>%s</td><td class="st">%s</td><td class="small">%s</td>'
                   '<td class="small">%s</td></tr>' % ("open" if demanding and r["status"] == "open" else "", e(r["ref"]),
                                                     e(r["name"]), e(r["level"]), e(r["status"]), items,
                                                     e(r["justification"]) or "-"))
    if last is not None:
        out.append("</table>")
    t = m["target"]
    return """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>octoguard technique matrix</title>
<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px} table{border-collapse:collapse;font-size:13px}
td,th{border:1px solid #ccc;padding:3px 6px;vertical-align:top} tr.open td.st{color:#c62828;font-weight:bold}
.small{font-size:11px;color:#555}</style></head>
<body data-techniques="0">
<h1>Technique matrix of commit %s: IEC 61508-3 SIL %d, ISO 13849-1 PL %s</h1>
<p id="summary">%d techniques; %d highly recommended (or required) at this target: %d provided by a passing item, %d
justified, %d by an alternative, %d open%s. Levels and names only, from docs/techniques.toml; the standards' text is
not reproduced. Back to the <a href="index.html">bundle</a>.</p>
%s
<script>document.body.dataset.techniques = document.querySelectorAll("tr.tech").length;</script>
</body></html>
""" % (e(ev.get("commit", "?")[:12]), t["sil"], e(t["pl"]), m["techniques"], m["highly_recommended"], m["provided"],
       m["justified"], m["by_alternative"], len(m["open"]), (": " + e("; ".join(m["open"]))) if m["open"] else "",
       "\n".join(out))
