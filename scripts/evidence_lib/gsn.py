"""The assurance case: a GSN argument built from docs/safety.toml, the
requirement set and one bundle's judged results.

    top goal -> strategy over the hazards -> one goal per hazard
      -> the safety goals that answer it (with their assumptions in context)
      -> strategy over the requirements that refine each goal
      -> one goal per requirement -> one solution per verification item

A solution is an item of the bundle (a test pattern, a property, a fuzz
target, an obligation, a negative control) with its status and the SHA-256
of its record. The late-warning goal's timing branch has a solution of its
own: the bundle's timing table, in which the work bound's predicted worst
cycle must exceed the measured worst on every workload. The wrong-model
goal's mutation branch has one too: the full mutation run of the file
formats recorded in docs/mutation-runs, judged against the current source
(mutation_record.py) and copied into the bundle as mutation_records.

Status: a solution that failed, is missing from the bundle or is stale is
open; a goal or strategy is open when anything it rests on is open
(inherited), else supported. Undeveloped goals are shown and counted and do
not open their parents. The structural checks (check()) refuse a dangling
reference, a cycle, an unsupported goal that is not marked undeveloped, and
links of the wrong kind; the bundle's verdict fails on any of them.

Written as YAML that gsn2x reads (node ids by prefix: G goal, S strategy,
Sn solution, C context, A assumption, J justification; supportedBy,
inContextOf, undeveloped), drawn with graphviz's dot, and shown in case.html."""
import hashlib
import html as htmlmod
import json
import os
import shutil
import subprocess

import yaml

from . import safety

TIMING_HEADING = "The work bound's predicted worst cycle against the measured one"
TIMING_COLUMN = "prediction >= worst"
MUTATION_SCOPE = "file formats"  # mutation_record.SCOPES: the scope the wrong-model branch rests on


def kind_of(nid):
    """The GSN element kind from the id's prefix, as gsn2x reads it."""
    for prefix, kind in (("Sn", "solution"), ("G", "goal"), ("S", "strategy"), ("C", "context"),
                         ("A", "assumption"), ("J", "justification")):
        if nid.startswith(prefix):
            return kind
    return None


def _hash(obj):
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()


def _timing_solution(ev):
    """The timing branch's solution: (status, text, record)."""
    tables = []
    t = ev.get("timing") or {}
    for part in t.get("per_machine") or ([t] if t else []):
        tables += [x for x in part.get("tables", []) if x.get("heading") == TIMING_HEADING]
    if not tables:
        return "missing", "this bundle has no timing stage: the prediction is not shown against a measurement", None
    rows, bad = 0, []
    for tb in tables:
        col = tb["columns"].index(TIMING_COLUMN) if TIMING_COLUMN in tb["columns"] else None
        for row in tb["rows"]:
            rows += 1
            if col is None or row[col] != "yes":
                bad.append(row[0])
    stage = (ev.get("stages", {}).get("timing") or {}).get("status", "pass")
    if bad or stage != "pass" or rows == 0:
        return "fail", "prediction below the measured worst cycle on: %s" % (", ".join(bad) or "(no workload)"), tables
    return "pass", "on %d workloads the bound's predicted worst cycle exceeds the measured worst" % rows, tables


def build(ev, reqdata, sdata):
    """The case as {id: node}; a node has kind, text, supportedBy,
    inContextOf, undeveloped, and (solutions) status, hash, detail."""
    nodes = {}

    def add(nid, text, **kw):
        n = {"kind": kind_of(nid), "text": text, "supportedBy": [], "inContextOf": []}
        n.update(kw)
        nodes[nid] = n
        return n

    judged = {r["id"]: r for r in ev.get("requirements", [])}
    goals = {g["id"]: g for g in sdata.get("goal", [])}
    add("G_top", "Used as its assumptions state, octoguard warns of every imminent collision in time, and fails safe "
        "when it cannot.", inContextOf=["C_function", "C_bundle", "C_hazards"], supportedBy=["S_hazards"])
    add("C_function", "Speed and separation monitoring of robot arms: ISO 10218-1/-2:2025 (the protective separation "
        "distance of ISO/TS 15066), software under IEC 61508-3 or ISO 13849-1.")
    add("C_bundle", "Evidence bundle of commit %s (%s profile%s), made %s." % (
        ev.get("commit", "?")[:12], ev.get("profile", "?"), ", dirty tree" if ev.get("dirty") else "", ev.get("made", "?")))
    add("C_hazards", "The hazards the monitor itself can cause or fail to prevent: docs/safety.toml.")
    add("S_hazards", "Argue over each hazard in turn.", inContextOf=["J_hazards"],
        supportedBy=["G_" + h["id"] for h in sdata.get("hazard", [])])
    add("J_hazards", "The cell's own hazard analysis, the reviews and the assessor's judgement stay with people: "
        "this case argues the monitor's part.")
    for h in sdata.get("hazard", []):
        add("G_" + h["id"], "%s (%s) is answered." % (h["id"], h["title"]), inContextOf=["C_" + h["id"]],
            supportedBy=["G_" + g for g in goals if h["id"] in goals[g].get("hazards", [])])
        add("C_" + h["id"], h["text"])
    by_goal = {g: [] for g in goals}
    for r in reqdata.get("requirement", []):
        for g in r.get("goals", []):
            by_goal.setdefault(g, []).append(r["id"])
    for a in sdata.get("assumption", []):
        add("A_" + a["id"], "%s: %s Owner: %s. Stated by: %s." % (a["id"], a["text"], a["owner"], a["carried_by"]))
    for gid, g in goals.items():
        sup = []
        if by_goal.get(gid):
            sup.append("S_" + gid)
            add("S_" + gid, "Argue over the requirements that refine %s." % gid,
                supportedBy=["G_" + r for r in by_goal[gid]])
        for k, text in enumerate(g.get("undeveloped", []), 1):
            add("G_%s_u%d" % (gid, k), text, undeveloped=True)
            sup.append("G_%s_u%d" % (gid, k))
        add("G_" + gid, "%s %s: %s" % (gid, g["title"], g["text"]), supportedBy=sup,
            inContextOf=["A_" + a for a in g.get("assumptions", [])])
    # The late-warning branch: the cycle's work bound against the measured worst cycle.
    if "SG-3" in goals:
        status, detail, record = _timing_solution(ev)
        add("G_timing", "On every benchmark workload, the work bound's predicted worst cycle (t0 + c W) exceeds the "
            "measured worst cycle.", supportedBy=["Sn_timing"])
        add("Sn_timing", "timing: %s" % TIMING_HEADING, status=status, detail=detail,
            hash=_hash(record) if record is not None else "")
        nodes["G_SG-3"]["supportedBy"].insert(0, "G_timing")
    # The wrong-model branch: the file formats judged by a full mutation run.
    if "SG-5" in goals:
        rec = (ev.get("mutation_records") or {}).get(MUTATION_SCOPE)
        claim = ("The file formats' readers and writers (src/io, include/octoguard/io) are judged by a full mutation run "
                 "on the current source: at least 95 % of the non-equivalent mutants killed, and every survivor killed "
                 "when judged again or argued equivalent.")
        if rec and rec.get("status") == "missing":
            # No run recorded yet: a visible gap, not a pass and not a failure.
            add("G_mutation_io", claim + " Undeveloped: " + rec["detail"] + ".", undeveloped=True)
        else:
            if rec:
                status, detail = rec["status"], rec["detail"]
            else:
                status, detail = "missing", "this bundle carries no judged record of the %s' full mutation run" % MUTATION_SCOPE
            add("G_mutation_io", claim, supportedBy=["Sn_mutation_io"])
            add("Sn_mutation_io", "mutation: the full run of the %s (docs/mutation-runs)" % MUTATION_SCOPE, status=status,
                detail=detail, hash=_hash(rec) if rec else "")
        nodes["G_SG-5"]["supportedBy"].insert(0, "G_mutation_io")
    for r in reqdata.get("requirement", []):
        j = judged.get(r["id"])
        sup = []
        items = j["items"] if j else []
        stale = bool(j and j.get("outdated"))
        for k, it in enumerate(items, 1):
            sid = "Sn_%s_%d" % (r["id"], k)
            detail = it["detail"] + ("; stale: %s is OUTDATED (changed since its links were reviewed)" % r["id"]
                                     if stale else "")
            add(sid, "%s: %s" % (it["kind"], it["name"]), status="stale" if stale else it["status"], detail=detail,
                hash=_hash(it))
            sup.append(sid)
        if not items:
            sid = "Sn_%s_0" % r["id"]
            add(sid, "the bundle judged no item of %s" % r["id"], status="missing", detail="not in this bundle", hash="")
            sup.append(sid)
        add("G_" + r["id"], "%s: %s" % (r["id"], r["text"]), supportedBy=sup)
    statuses(nodes)
    return nodes


def statuses(nodes):
    """Sets each node's `open` (it or anything it rests on is open) and
    `undeveloped_below` (undeveloped goals it rests on), bottom up."""
    memo = {}

    def visit(nid, stack):
        if nid in memo:
            return memo[nid]
        if nid in stack or nid not in nodes:
            return (False, 0)  # check() reports cycles and dangling references
        n = nodes[nid]
        stack.add(nid)
        is_open = n["kind"] == "solution" and n.get("status") != "pass"
        und = 0
        for c in n.get("supportedBy", []):
            o, u = visit(c, stack)
            is_open |= o
            und += u + (1 if nodes.get(c, {}).get("undeveloped") else 0)
        stack.discard(nid)
        memo[nid] = (is_open, und)
        return memo[nid]

    for nid, n in nodes.items():
        n["open"], n["undeveloped_below"] = visit(nid, set())


def check(nodes):
    """Structural problems (empty: the case is well-formed)."""
    problems = []
    roots = [i for i, n in nodes.items() if n["kind"] == "goal" and not any(
        i in m.get("supportedBy", []) for m in nodes.values())]
    for nid, n in sorted(nodes.items()):
        if n["kind"] is None:
            problems.append("%s: an id of no GSN kind (G, S, Sn, C, A, J)" % nid)
            continue
        for ref in n.get("supportedBy", []):
            if ref not in nodes:
                problems.append("%s is supported by %s, which is not in the case (dangling)" % (nid, ref))
            elif nodes[ref]["kind"] not in ("goal", "strategy", "solution"):
                problems.append("%s is supported by %s, a %s" % (nid, ref, nodes[ref]["kind"]))
        for ref in n.get("inContextOf", []):
            if ref not in nodes:
                problems.append("%s is in the context of %s, which is not in the case (dangling)" % (nid, ref))
            elif nodes[ref]["kind"] not in ("context", "assumption", "justification"):
                problems.append("%s is in the context of %s, a %s" % (nid, ref, nodes[ref]["kind"]))
        if n["kind"] in ("solution", "context", "assumption", "justification") and n.get("supportedBy"):
            problems.append("%s, a %s, is supported by something" % (nid, n["kind"]))
        if n["kind"] in ("goal", "strategy") and not n.get("supportedBy") and not n.get("undeveloped"):
            problems.append("%s is neither supported nor marked undeveloped" % nid)
        if n.get("undeveloped") and n.get("supportedBy"):
            problems.append("%s is marked undeveloped but supported" % nid)
    if len(roots) != 1:
        problems.append("the case has %d top goals (%s), not one" % (len(roots), ", ".join(sorted(roots)) or "none"))
    # Cycles over supportedBy, by depth-first search.
    colour = {}

    def dfs(nid, path):
        colour[nid] = 1
        for c in nodes[nid].get("supportedBy", []):
            if c not in nodes:
                continue
            if colour.get(c) == 1:
                loop = path[path.index(c):] + [c] if c in path else [nid, c]
                problems.append("cycle: %s" % " -> ".join(loop))
            elif c not in colour:
                dfs(c, path + [c])
        colour[nid] = 2

    for nid in sorted(nodes):
        if nid not in colour:
            dfs(nid, [nid])
    return problems


def summary(nodes, problems):
    goals = [n for n in nodes.values() if n["kind"] == "goal"]
    sols = [n for n in nodes.values() if n["kind"] == "solution"]
    top = nodes.get("G_top", {})
    return {"nodes": len(nodes), "goals": len(goals), "open_goals": sum(1 for g in goals if g["open"]),
            "undeveloped_goals": sum(1 for g in goals if g.get("undeveloped")),
            "solutions": len(sols), "open_solutions": sum(1 for s in sols if s["open"]),
            "top_open": bool(top.get("open", True)), "problems": problems}


def to_yaml(nodes):
    """gsn2x's format: one mapping per node id."""
    out = {}
    for nid, n in nodes.items():
        m = {"text": n["text"]}
        if n.get("supportedBy"):
            m["supportedBy"] = list(n["supportedBy"])
        if n.get("inContextOf"):
            m["inContextOf"] = list(n["inContextOf"])
        if n.get("undeveloped"):
            m["undeveloped"] = True
        if n["kind"] == "solution":
            m["layer1"] = "status: %s (%s)" % (n.get("status"), n.get("detail", ""))
            if n.get("hash"):
                m["layer2"] = "sha256: %s" % n["hash"]
        if n["kind"] in ("goal", "strategy", "solution"):
            m["classes"] = ["open" if n["open"] else ("undeveloped" if n.get("undeveloped") else "supported")]
        out[nid] = m
    head = ("# The assurance case of one evidence bundle, generated by scripts/evidence.py\n"
            "# (scripts/evidence_lib/gsn.py) from docs/safety.toml, docs/requirements.toml and the\n"
            "# bundle's results. gsn2x reads it: gsn2x case.gsn.yaml\n")
    return head + yaml.safe_dump(out, sort_keys=False, allow_unicode=True, width=100)


def _wrap(text, width=34, lines=6):
    words, out, cur = text.split(), [], ""
    for w in words:
        if len(cur) + len(w) + 1 > width and cur:
            out.append(cur)
            cur = w
        else:
            cur = (cur + " " + w).strip()
    if cur:
        out.append(cur)
    if len(out) > lines:
        out = out[:lines]
        out[-1] += " ..."
    return "\\n".join(o.replace("\\", "\\\\").replace('"', '\\"') for o in out)


SHAPES = {"goal": 'shape=box', "strategy": 'shape=parallelogram', "solution": 'shape=circle, fixedsize=true, width=1.3',
          "context": 'shape=box, style="rounded"', "assumption": 'shape=ellipse, xlabel="A"',
          "justification": 'shape=ellipse, xlabel="J"'}


def to_dot(nodes, overview=False):
    """The drawing. The full one, left to right: a goal supported by
    solutions only (a requirement's items) has them folded into one node that
    counts them and their open ones. The overview: down to the
    strategies over the requirements, each folding everything below it into
    one node. case.html's table and the YAML list every node."""
    lines = ["digraph case {", '  graph [rankdir=%s, nodesep=0.15, ranksep=0.5, fontname="Helvetica"];'
             % "LR", '  node [fontname="Helvetica", fontsize=9];', '  edge [arrowsize=0.6];']
    folded = {}
    for nid, n in nodes.items():
        sup = n.get("supportedBy", [])
        if overview and n["kind"] == "strategy" and sup and all(c.startswith("G_REQ-") for c in sup):
            below, todo = set(), list(sup)
            while todo:
                x = todo.pop()
                if x in nodes and x not in below:
                    below.add(x)
                    todo += nodes[x].get("supportedBy", [])
            folded[nid] = sorted(below)
        elif not overview and n["kind"] == "goal" and len(sup) > 1 and all(
                nodes.get(c, {}).get("kind") == "solution" for c in sup):
            folded[nid] = sup
    hidden = {c for sup in folded.values() for c in sup}
    for gid, sup in folded.items():
        sols = [c for c in sup if nodes[c]["kind"] == "solution"]
        bad = [c for c in sols if nodes[c]["open"]]
        colour = "#c62828" if bad else "#2e7d32"
        reqs = sum(1 for c in sup if c.startswith("G_REQ-"))
        label = "%s%d solutions\\n%d open" % ("%d requirements\\n" % reqs if reqs else
                                              "%s_*\\n" % gid.replace("G_", "Sn_", 1), len(sols), len(bad))
        lines.append('  "%s/items" [%s, color="%s", penwidth=1.6, label="%s"];' % (gid, SHAPES["solution"], colour, label))
        lines.append('  "%s" -> "%s/items";' % (gid, gid))
    for nid, n in nodes.items():
        if nid in hidden:
            continue
        if n["kind"] in ("goal", "strategy", "solution"):
            colour = "#c62828" if n["open"] else ("#ef6c00" if n.get("undeveloped") else "#2e7d32")
        else:
            colour = "#555555"
        width = 18 if n["kind"] == "solution" else 34
        label = "%s\\n%s" % (nid, _wrap(n["text"], width, 4 if n["kind"] == "solution" else 5))
        if n.get("undeveloped"):
            label += "\\n(undeveloped)"
        lines.append('  "%s" [%s, color="%s", penwidth=1.6, label="%s", id="%s"];' % (nid, SHAPES[n["kind"]], colour, label, nid))
    for nid, n in nodes.items():
        if nid in hidden:
            continue
        for c in n.get("supportedBy", []):
            if c not in hidden:
                lines.append('  "%s" -> "%s";' % (nid, c))
        for c in n.get("inContextOf", []):
            lines.append('  "%s" -> "%s" [arrowhead=empty, style=dashed];' % (nid, c))
    lines.append("}")
    return "\n".join(lines) + "\n"


def write(ev, reqdata, out, sdata=None):
    """Builds the case of a judged bundle and writes case.gsn.yaml, case.dot,
    case.svg (dot) and case.html into it. Returns the summary; a missing dot
    is a problem of the case (scripts/setup.sh installs graphviz)."""
    sdata = sdata or safety.load_checked(reqdata)
    nodes = build(ev, reqdata, sdata)
    problems = check(nodes)
    with open(os.path.join(out, "case.gsn.yaml"), "w", encoding="utf-8") as f:
        f.write(to_yaml(nodes))
    dot = shutil.which("dot")
    svg = ""
    for name, overview in (("case", True), ("case-full", False)):
        with open(os.path.join(out, name + ".dot"), "w", encoding="utf-8") as f:
            f.write(to_dot(nodes, overview))
        if not dot:
            continue
        p = subprocess.run([dot, "-Tsvg", os.path.join(out, name + ".dot"), "-o", os.path.join(out, name + ".svg")],
                           capture_output=True, text=True, timeout=600)
        if p.returncode != 0:
            problems.append("dot failed on %s.dot (exit %d): %s" % (name, p.returncode, p.stderr.strip()[-300:]))
        elif overview:
            svg = "case.svg"
    if not dot:
        problems.append("dot (graphviz) not found: case.svg not drawn (scripts/setup.sh installs graphviz)")
    s = summary(nodes, problems)
    with open(os.path.join(out, "case.html"), "w", encoding="utf-8") as f:
        f.write(page(nodes, s, ev, svg))
    return s


def page(nodes, s, ev, svg):
    e = htmlmod.escape
    rows = []
    order = {"goal": 0, "strategy": 1, "solution": 2, "assumption": 3, "context": 4, "justification": 5}
    for nid, n in sorted(nodes.items(), key=lambda kv: (order[kv[1]["kind"]], kv[0])):
        if n["kind"] in ("goal", "strategy", "solution"):
            st = "open" if n["open"] else ("undeveloped" if n.get("undeveloped") else "supported")
            if n["kind"] == "solution":
                st += " (%s)" % n.get("status")
            elif n["open"] and n["kind"] == "goal":
                st += " (inherited)" if not n.get("undeveloped") else ""
            if n.get("undeveloped_below"):
                st += "; %d undeveloped below" % n["undeveloped_below"]
        else:
            st = "-"
        rows.append('<tr class="node %s" id="n-%s"><td>%s</td><td>%s</td><td>%s</td><td class="st">%s</td><td>%s</td>'
                    '<td class="small">%s</td></tr>' % (
                        "open" if n.get("open") else "", e(nid), e(nid), n["kind"], e(n["text"]), e(st),
                        e(n.get("detail", "")), e(n.get("hash", "")[:16])))
    verdict = "OPEN" if s["top_open"] or s["problems"] else "SUPPORTED"
    probs = "".join("<li>%s</li>" % e(p) for p in s["problems"]) or "<li>none</li>"
    img = '<p><a href="case.svg"><img src="case.svg" alt="the assurance case drawn by dot" style="width:100%%"></a></p>' if svg else ""
    return """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>octoguard assurance case, %(commit)s</title>
<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px} table{border-collapse:collapse;font-size:13px}
td,th{border:1px solid #ccc;padding:3px 6px;vertical-align:top} tr.open td.st{color:#c62828;font-weight:bold}
.small{font-size:11px;color:#555} .verdict{font-size:20px;font-weight:bold}</style></head>
<body data-nodes="0">
<h1>Assurance case of commit %(commit)s (%(profile)s profile)</h1>
<p class="verdict" id="verdict">Top goal: %(verdict)s</p>
<p>%(goals)d goals (%(open_goals)d open, %(undeveloped)d undeveloped), %(solutions)d solutions (%(open_solutions)d open),
%(nodes)d nodes in all. A solution is open when its item failed, is missing from this bundle or is stale; a goal is
open when anything it rests on is open. The YAML (<a href="case.gsn.yaml">case.gsn.yaml</a>) is gsn2x's format;
the drawings are graphviz's: the overview below, down to the strategies over the requirements, each folding what it
rests on into one node that counts its solutions (<a href="case.dot">case.dot</a>), and the whole case left to right,
each requirement's solutions folded into one node (<a href="case-full.svg">case-full.svg</a>,
<a href="case-full.dot">case-full.dot</a>). Green: supported; red: something below is open; orange: undeveloped.
The table lists every node.
Back to the <a href="index.html">bundle</a>.</p>
<h2>Structural checks</h2><ul id="problems">%(probs)s</ul>
%(img)s
<h2>Nodes</h2>
<table id="nodes"><tr><th>id</th><th>kind</th><th>text</th><th>status</th><th>detail</th><th>sha256</th></tr>
%(rows)s
</table>
<script>document.body.dataset.nodes = document.querySelectorAll("tr.node").length;</script>
</body></html>
""" % {"commit": e(ev.get("commit", "?")[:12]), "profile": e(ev.get("profile", "?")), "verdict": verdict,
       "goals": s["goals"], "open_goals": s["open_goals"], "undeveloped": s["undeveloped_goals"],
       "solutions": s["solutions"], "open_solutions": s["open_solutions"], "nodes": s["nodes"], "probs": probs,
       "img": img, "rows": "\n".join(rows)}
