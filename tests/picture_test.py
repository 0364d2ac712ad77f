#!/usr/bin/env python3
"""Pictures (REQ-PIC-1, REQ-PIC-2): `octoguard render`, `reproduce --picture` and
`run --pictures` write SVG that parses, holds the expected elements, and
renders in headless Chromium (a screenshot whose pixels show the highlighted
pair). Usage: picture_test.py CASE OCTOGUARD EXHAUSTIVE SOURCE_DIR WORK_DIR.

Cases: render-task3, reproduce-shrunk, run-pictures, readme-picture-current,
negative-checker-catches-broken-svg."""
import os
import re
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

NS = "{http://www.w3.org/2000/svg}"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--hide-scrollbars"]


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def run(cmd, expect=0):
    p = subprocess.run(cmd, capture_output=True, text=True)
    print("$ " + " ".join(cmd) + "\n" + p.stdout + p.stderr)
    if expect is not None and p.returncode != expect:
        fail("%s exited %d, expected %d" % (cmd[0], p.returncode, expect))
    return p.stdout


def check_svg(path, primitives=None, highlight=(), pairs_min=1, cells=False, marked=False):
    """Parses the SVG and checks its structure; returns a list of problems."""
    problems = []
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        return ["does not parse: %s" % e]
    if root.tag != NS + "svg":
        return ["the root is %s, not svg" % root.tag]
    views = [g for g in root.iter(NS + "g") if g.get("class") == "view"]
    ids = sorted(g.get("id") for g in views)
    if ids != ["view-front", "view-oblique", "view-side", "view-top"]:
        problems.append("views %s, expected top, front, side and oblique" % ids)
    for g in views:
        prims = [e for e in g.iter(NS + "g") if (e.get("class") or "").startswith("primitive")]
        if primitives is not None and len(prims) != primitives:
            problems.append("%s holds %d primitives, expected %d" % (g.get("id"), len(prims), primitives))
        # The whole scene is shown: every primitive's drawn points (polygon
        # corners, circle centres, segment ends) lie inside its view's panel.
        panel = next((e for e in g if e.tag == NS + "rect"), None)
        if panel is None:
            problems.append("%s has no panel" % g.get("id"))
        else:
            x0, y0 = float(panel.get("x")), float(panel.get("y"))
            x1, y1 = x0 + float(panel.get("width")), y0 + float(panel.get("height"))
            for prim in prims:
                pts = []
                for e in prim.iter():
                    if e.tag == NS + "polygon":
                        pts += [tuple(float(c) for c in xy.split(",")) for xy in e.get("points").split()]
                    elif e.tag == NS + "circle":
                        pts.append((float(e.get("cx")), float(e.get("cy"))))
                    elif e.tag == NS + "line":
                        pts += [(float(e.get("x1")), float(e.get("y1"))), (float(e.get("x2")), float(e.get("y2")))]
                out = [(x, y) for x, y in pts if not (x0 - 0.5 <= x <= x1 + 0.5 and y0 - 0.5 <= y <= y1 + 0.5)]
                if out:
                    problems.append("%s: %s is drawn outside its panel, at %s" % (g.get("id"), prim.get("data-name"), out[0]))
                    break
        names = {e.get("data-name") for e in prims if "highlight" in e.get("class")}
        for h in highlight:
            if h not in names:
                problems.append("%s: %s is not highlighted (highlighted: %s)" % (g.get("id"), h, sorted(names)))
        pairs = [e for e in g.iter(NS + "g") if e.get("class") == "pair"]
        if len(pairs) < pairs_min:
            problems.append("%s holds %d pairs, expected at least %d" % (g.get("id"), len(pairs), pairs_min))
        for p in pairs:
            text = "".join(p.itertext())
            if not re.search(r"gap -?[0-9.e+-]+ m", text):
                problems.append("%s: a pair without its gap: %r" % (g.get("id"), text))
        if cells and not any(e.get("class") == "cell" for e in g.iter(NS + "polygon")):
            problems.append("%s: no octree leaf drawn" % g.get("id"))
        if marked and not any(e.get("class") == "marked-cell" for e in g.iter(NS + "polygon")) and not any(
                "leaf" in (e.get("class") or "") for e in g.iter(NS + "g")):
            problems.append("%s: no leaf of the pair drawn" % g.get("id"))
    groups = {g.get("id") for g in root.iter(NS + "g")}
    for need in ("legend", "scale-bar"):
        if need not in groups:
            problems.append("no %s" % need)
    legend = "".join(next((g for g in root.iter(NS + "g") if g.get("id") == "legend"), root).itertext())
    if pairs_min and "required clearance" not in legend:
        problems.append("the legend does not give the clearance: %r" % legend[:200])
    bar = "".join(next((g for g in root.iter(NS + "g") if g.get("id") == "scale-bar"), root).itertext())
    if not re.search(r"[0-9.]+ m", bar):
        problems.append("the scale bar has no length: %r" % bar)
    return problems


def png_pixels(path):
    """(width, height, rows of RGB(A) bytes) of an 8-bit, non-interlaced PNG."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("%s is not a PNG" % path)
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or interlace != 0 or colour not in (2, 6):
                fail("unexpected PNG format (depth %d, colour %d, interlace %d)" % (depth, colour, interlace))
            bpp = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def browser(svg, png):
    """Opens the SVG in headless Chromium: the DOM must be the SVG (no parser
    error page), and the screenshot must show red pixels (the pair)."""
    exe = shutil.which("chromium")
    if not exe:
        fail("chromium not found (scripts/setup.sh installs it)")
    url = "file://" + os.path.abspath(svg)
    dom = subprocess.run([exe, *FLAGS, "--dump-dom", url], capture_output=True, text=True, timeout=120).stdout
    if "<svg" not in dom or "parsererror" in dom or "This page contains the following errors" in dom:
        fail("chromium did not render the SVG: %r" % dom[:300])
    subprocess.run([exe, *FLAGS, "--window-size=1000,1150", "--screenshot=" + os.path.abspath(png), url],
                   capture_output=True, text=True, timeout=120)
    if not os.path.exists(png) or os.path.getsize(png) == 0:
        fail("chromium wrote no screenshot")
    w, h, bpp, rows = png_pixels(png)
    red = sum(1 for row in rows for x in range(0, w * bpp, bpp)
              if row[x] > 180 and row[x + 1] < 140 and row[x + 2] < 140)
    print("chromium: %dx%d screenshot %s, %d red pixels" % (w, h, png, red))
    if red < 20:
        fail("the screenshot shows no highlighted pair (%d red pixels)" % red)


def outside_panel(text):
    """The picture with the first drawn point of its first primitive moved far out of its panel."""
    ET.register_namespace("", NS[1:-1])
    root = ET.fromstring(text)
    for g in root.iter(NS + "g"):
        if not (g.get("class") or "").startswith("primitive"):
            continue
        for e in g.iter():
            if e.tag == NS + "polygon":
                e.set("points", "-500,-500 " + e.get("points"))
                return ET.tostring(root, encoding="unicode")
            if e.tag in (NS + "circle", NS + "line"):
                e.set("cx" if e.tag == NS + "circle" else "x1", "-500")
                return ET.tostring(root, encoding="unicode")
    return text


def main():
    case, og, exhaustive, src, work = sys.argv[1:6]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    paper = os.path.join(src, "scenarios", "paper")
    if case == "render-task3":
        # The paper's task 3 at its first imminent collision (cycle 302), with the octree.
        svg = os.path.join(work, "task3.svg")
        out = run([og, "render", os.path.join(paper, "scene.json"), os.path.join(paper, "task3.csv"), "--octree", "-o", svg])
        if "render: cycle 302," not in out:
            fail("the first imminent collision of task 3 is cycle 302")
        problems = check_svg(svg, primitives=35, highlight=("right/link5", "table_front/top"), cells=True, marked=True)
        if problems:
            fail("; ".join(problems))
        browser(svg, os.path.join(work, "task3.png"))
        # --pair draws a chosen pair even when it is not imminent.
        svg2 = os.path.join(work, "pair.svg")
        run([og, "render", os.path.join(paper, "scene.json"), "--pair", "left/link7", "right/link7", "-o", svg2])
        problems = check_svg(svg2, primitives=35, highlight=("left/link7", "right/link7"))
        if problems:
            fail("--pair: " + "; ".join(problems))
        run([og, "render", os.path.join(paper, "scene.json"), "--pair", "left/link7", "nope", "-o", svg2], expect=2)
    elif case == "reproduce-shrunk":
        # A counterexample (the exhaustive check's planted bug), shrunk, drawn at its divergence.
        case_file = os.path.join(work, "planted.json")
        run([exhaustive, "--bound", "quick", "--planted", "--case-out", case_file], expect=None)
        small = os.path.join(work, "small.json")
        run([og, "reproduce", case_file, "--shrink", small], expect=1)
        svg = os.path.join(work, "counterexample.svg")
        out = run([og, "reproduce", small, "--picture", svg], expect=1)
        if "picture of the divergence written to" not in out:
            fail("reproduce did not write the picture")
        problems = check_svg(svg, highlight=("primitive 1",), marked=True)
        legend = "".join(ET.parse(svg).getroot().itertext())
        if "exact squared" not in legend:
            problems.append("the exact distance is not shown")
        if problems:
            fail("; ".join(problems))
        browser(svg, os.path.join(work, "counterexample.png"))
    elif case == "run-pictures":
        # run --pictures: one picture per new imminent pair (the dual arm: one approach, one pair).
        d = os.path.join(src, "scenarios", "dual_iiwa")
        folder = os.path.join(work, "pictures")
        run([og, "run", os.path.join(d, "scene.json"), os.path.join(d, "approach.csv"), "-q", "--pictures", folder], expect=1)
        files = sorted(os.listdir(folder))
        print("pictures: %s" % files)
        if files != ["cycle-736-dual_left_iiwa_link_7--dual_right_iiwa_link_7.svg"]:
            fail("expected one picture, of cycle 736, got %s" % files)
        problems = check_svg(os.path.join(folder, files[0]), primitives=2,
                             highlight=("dual/left_iiwa_link_7", "dual/right_iiwa_link_7"), marked=True)
        if problems:
            fail("; ".join(problems))
    elif case == "render-whole-scene":
        # The whole scene is in every view at one scale, also when it is tall
        # and lies below the origin (the scale follows each view's extent,
        # not its coordinates; found by mutation analysis, picture.cpp:226).
        scene = os.path.join(work, "tall.json")
        with open(scene, "w") as f:
            f.write('{"format": "octoguard-scene/1", "workspace": {"origin_m": [-4, -4, -4], "edge_m": 8},\n'
                    ' "timing": {"cycle_s": 0.01}, "robots": [],\n'
                    ' "objects": [{"name": "post", "pose": {"xyz_m": [0, 0, -1]}, "shape": {"type": "box", "half_extents_m": [0.2, 0.2, 2]}},\n'
                    '             {"name": "ball", "pose": {"xyz_m": [0.5, 0, -2.5]},\n'
                    '              "shape": {"type": "sphere", "center_m": [0, 0, 0], "radius_m": 0.2}}]}\n')
        svg = os.path.join(work, "tall.svg")
        run([og, "render", scene, "-o", svg])
        problems = check_svg(svg, primitives=2, pairs_min=0)
        if problems:
            fail("; ".join(problems))
    elif case == "readme-picture-current":
        # The picture the README and docs/formats.md show is what `render` makes now.
        svg = os.path.join(work, "task3.svg")
        os.chdir(src)  # the committed picture names the files relative to the source tree
        run([og, "render", "scenarios/paper/scene.json", "scenarios/paper/task3.csv", "--octree", "-o", svg])
        committed = os.path.join(src, "docs", "pictures", "task3-first-collision.svg")
        if open(svg, "rb").read() != open(committed, "rb").read():
            fail("docs/pictures/task3-first-collision.svg is stale: run `octoguard render scenarios/paper/scene.json "
                 "scenarios/paper/task3.csv --octree -o docs/pictures/task3-first-collision.svg` in the source tree")
    elif case == "negative-checker-catches-broken-svg":
        # The checks can fail: a truncated picture, one without a view, one without the pair,
        # one without the highlight, one with a primitive outside its panel.
        svg = os.path.join(work, "task3.svg")
        run([og, "render", os.path.join(paper, "scene.json"), os.path.join(paper, "task3.csv"), "-o", svg])
        text = open(svg).read()
        broken = {
            "truncated": text[: len(text) // 2],
            "no-oblique": text.replace('id="view-oblique"', 'id="view-other"'),
            "no-pair": re.sub(r'<g class="pair">.*?</g>\n', "", text),
            "no-highlight": text.replace("primitive highlight", "primitive static"),
            # A primitive moved out of its panel (the whole-scene check).
            "outside-panel": outside_panel(text),
        }
        for name, t in broken.items():
            p = os.path.join(work, name + ".svg")
            open(p, "w").write(t)
            problems = check_svg(p, primitives=35, highlight=("right/link5",))
            print("%s: %s" % (name, problems))
            if not problems:
                fail("the checker passed a broken picture (%s)" % name)
        print("negative control: every broken picture was caught")
    else:
        fail("unknown case " + case)
    print("PASS " + case)


if __name__ == "__main__":
    main()
