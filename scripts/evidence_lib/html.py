"""index.html: one self-contained page (inline CSS, inline SVG, no external
resource) rendered with Jinja2 from evidence.json."""
import json
import os
import re

import jinja2
from markupsafe import Markup

from . import bundle

HERE = os.path.dirname(os.path.abspath(__file__))
GOALS = {"line": 95.0, "branch": 90.0, "mcdc": 85.0}

_env = jinja2.Environment(loader=jinja2.FileSystemLoader(HERE), autoescape=True, trim_blocks=True, lstrip_blocks=True)

_LINE_SVG = jinja2.Environment(autoescape=True).from_string("""
<svg xmlns="http://www.w3.org/2000/svg" width="{{ w }}" height="{{ h }}" role="img" aria-label="{{ title }}">
<text x="{{ w / 2 }}" y="14" text-anchor="middle">{{ title }}</text>
<line x1="50" y1="{{ h - 30 }}" x2="{{ w - 10 }}" y2="{{ h - 30 }}" stroke="#444"/>
<line x1="50" y1="24" x2="50" y2="{{ h - 30 }}" stroke="#444"/>
<text x="50" y="{{ h - 12 }}">0</text><text x="{{ w - 10 }}" y="{{ h - 12 }}" text-anchor="end">{{ xmax }} {{ xunit }}</text>
<text x="46" y="30" text-anchor="end">{{ ymax }}</text><text x="46" y="{{ h - 30 }}" text-anchor="end">0</text>
{% for s in series %}<polyline fill="none" stroke="{{ s.colour }}" stroke-width="2" points="{{ s.points }}"/>
<text x="{{ w - 12 }}" y="{{ 40 + 14 * loop.index0 }}" text-anchor="end" fill="{{ s.colour }}">{{ s.name }}</text>{% endfor %}
</svg>""")

_BAR_SVG = jinja2.Environment(autoescape=True).from_string("""
<svg xmlns="http://www.w3.org/2000/svg" width="{{ w }}" height="{{ h }}" role="img" aria-label="{{ title }}">
<text x="{{ w / 2 }}" y="14" text-anchor="middle">{{ title }}</text>
{% for b in bars %}<text x="{{ label_w - 4 }}" y="{{ b.y + 11 }}" text-anchor="end">{{ b.label }}</text>
{% for s in b.segs %}<rect x="{{ label_w }}" y="{{ b.y + s.dy }}" width="{{ s.width }}" height="4" fill="{{ s.colour }}"><title>{{ s.name }} {{ s.value }} us</title></rect>{% endfor %}
<text x="{{ label_w + b.maxw + 4 }}" y="{{ b.y + 11 }}">{{ b.text }}</text>{% endfor %}
{% for s in legend %}<rect x="{{ label_w + 110 * loop.index0 }}" y="{{ h - 14 }}" width="10" height="10" fill="{{ s.colour }}"/>
<text x="{{ label_w + 14 + 110 * loop.index0 }}" y="{{ h - 5 }}">{{ s.name }}</text>{% endfor %}
</svg>""")

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def growth_svg(progress):
    """Campaign growth: cumulative cases against minutes."""
    if not progress:
        return ""
    w, h = 520, 200
    xmax = max(p[0] for p in progress) or 1.0
    ymax = max(p[1] for p in progress) or 1
    pts = [(50 + (w - 60) * x / xmax, (h - 30) - (h - 54) * y / ymax) for x, y in [(0, 0)] + progress]
    series = [{"name": "cases, all properties", "colour": COLOURS[0], "points": " ".join("%.1f,%.1f" % p for p in pts)}]
    return Markup(_LINE_SVG.render(w=w, h=h, title="Property campaign growth", xmax="%.1f" % xmax, xunit="min",
                                   ymax=ymax, series=series))


def _num(s):
    try:
        return float(str(s).replace(" ", "").replace(",", ""))
    except ValueError:
        return None


def timing_svg(tables):
    """Cycle-time distribution per method (mean, p99, max) from the first
    cycle-time table."""
    t = next((t for t in tables if "mean us" in t["columns"] and "max us" in t["columns"]), None)
    if not t:
        return ""
    cols = {c: i for i, c in enumerate(t["columns"])}
    keys = [k for k in ("mean us", "median us", "p99 us", "max us") if k in cols]
    rows = []
    for r in t["rows"]:
        vals = [_num(r[cols[k]]) for k in keys]
        if all(v is not None for v in vals):
            rows.append((r[0], vals))
    if not rows:
        return ""
    vmax = max(max(v) for _, v in rows) or 1.0
    label_w, plot_w = 150, 360
    bars = []
    for i, (label, vals) in enumerate(rows):
        segs = [{"name": k, "value": v, "width": max(1.0, plot_w * v / vmax), "dy": 1 + 5 * j, "colour": COLOURS[j]}
                for j, (k, v) in enumerate(zip(keys, vals))]
        bars.append({"label": label, "y": 24 + 26 * i, "segs": segs, "maxw": max(s["width"] for s in segs),
                     "text": "max %s us" % vals[-1]})
    h = 24 + 26 * len(rows) + 24
    legend = [{"name": k, "colour": COLOURS[j]} for j, k in enumerate(keys)]
    return Markup(_BAR_SVG.render(w=label_w + plot_w + 110, h=h, title="Cycle time per method (%s)" % t["heading"],
                                  bars=bars, label_w=label_w, legend=legend))


def coverage_goals(cov):
    out = []
    src = cov.get("source")
    if src:
        out.append({"name": "line (llvm-cov 19, source-based)", **src["line"], "goal": GOALS["line"]})
        out.append({"name": "branch: each outcome of each source condition (llvm-cov 19)", **src["branch"], "goal": GOALS["branch"]})
    g = cov.get("gcovr")
    if g:
        out.append({"name": "line (g++ --coverage, gcovr)", **g["line"], "goal": GOALS["line"]})
        out.append({"name": "branch: g++'s object-code edges (gcovr)", **g["branch"], "goal": GOALS["branch"]})
    m = cov.get("mcdc")
    if m:
        d = m["decisions"]
        out.append({"name": "MC/DC decisions fully covered (llvm-cov 19)", "covered": d["fully_covered"], "total": d["total"],
                    "percent": d["percent"], "goal": GOALS["mcdc"]})
        out.append({"name": "MC/DC conditions covered (llvm-cov 19)", **m["conditions"], "goal": GOALS["mcdc"]})
    for o in out:
        o["met"] = o["percent"] >= o["goal"]
    return out


def coverage_rows(cov):
    mc = {f["file"]: f for f in cov.get("mcdc", {}).get("files", [])}
    rows = []
    for f in (cov.get("source") or cov.get("gcovr") or {}).get("files", []):
        m = mc.get(f["file"])
        pct = lambda a, b: 100.0 * a / b if b else 100.0
        rows.append(dict(f, line_pct=pct(f["lines_covered"], f["lines"]), branch_pct=pct(f["branches_covered"], f["branches"]),
                         mcdc="%d/%d" % (m["conditions_covered"], m["conditions"]) if m else "-",
                         mcdc_pct="%.1f" % pct(m["conditions_covered"], m["conditions"]) if m else "-"))
    return rows


def render(ev, out):
    timing = ev.get("timing") or {}
    parts = timing.get("per_machine") or ([timing] if timing else [])
    tables = []
    for p in parts:
        for t in p.get("tables", []):
            tables.append(dict(t, machine=p.get("machine", {}).get("cpu", "") if len(parts) > 1 else ""))
    files = [f for f in bundle.bundle_files(out) if f != "index.html"] + ["manifest.json"]
    tmpl = _env.get_template("index.html.j2")
    html = tmpl.render(ev=ev, goals=coverage_goals(ev.get("coverage", {})), coverage_rows=coverage_rows(ev.get("coverage", {})),
                       growth_svg=growth_svg(ev.get("properties", {}).get("progress", [])),
                       timing_svg=timing_svg(tables), timing_tables=tables, files=sorted(files))
    with open(os.path.join(out, "index.html"), "w", encoding="utf-8") as f:
        f.write(html)


def write_results(bundle_dir, page, note=""):
    """Replaces the results section of docs/evidence.md (between its markers)
    with the figures of a bundle: the docs never carry a hand-kept number."""
    with open(os.path.join(bundle_dir, "evidence.json"), encoding="utf-8") as f:
        ev = json.load(f)
    with open(os.path.join(bundle_dir, "manifest.json"), encoding="utf-8") as f:
        manifest = json.load(f)
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(HERE), autoescape=False, trim_blocks=True, lstrip_blocks=True)
    text = env.get_template("results.md.j2").render(
        ev=ev, dir=os.path.basename(os.path.normpath(bundle_dir)), goals=coverage_goals(ev.get("coverage", {})),
        coverage_rows=coverage_rows(ev.get("coverage", {})), note=note,
        total_seconds=manifest.get("seconds", sum(s["seconds"] for s in ev["stages"].values())))
    with open(page, encoding="utf-8") as f:
        doc = f.read()
    rx = re.compile(r"<!-- evidence:results:begin.*?<!-- evidence:results:end -->\n?", re.S)
    if not rx.search(doc):
        raise ValueError("%s has no evidence:results markers" % page)
    doc = rx.sub(lambda _: text, doc)
    with open(page, "w", encoding="utf-8") as f:
        f.write(doc)
