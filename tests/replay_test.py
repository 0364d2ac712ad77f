#!/usr/bin/python3
"""The replay pages in headless Chromium (ctest view:*; docs/formats.md,
"Replay pages").

    replay_test.py OCTOGUARD WORK [trace|trace-negative|case|case-negative|current|current-negative]

trace: writes the paper's task 3 as a page (octoguard view, and octoguard
run --view) and checks, each in a Chromium of its own (WebGL through
SwiftShader):
  - the console stays free of messages (the page writes none);
  - at the first imminent cycle (302) the screenshot shows the highlight
    colour where the page's projection puts the pair's primitives;
  - at another cycle (a scrub back to cycle 100, before it) the same pixels differ;
  - two ArrowRight keys step the cycle shown from 302 to 304;
case (a build with the exact oracle): a case's page (octoguard reproduce
--view of tests/inputs/planted-diagonal-skip.case.json) starts at its
divergence and marks it.
current: the showcase pages of docs/replays/ are current.
The -negative modes run each check against a page broken on purpose (a
script that throws, another highlight colour, a scrub that goes nowhere,
keys that do nothing, a divergence left unmarked; another scene's page) and
must fail. Standard library
only: the screenshot is decoded by tests/picture_test.py's PNG reader."""
import json
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from picture_test import png_pixels  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
FLAGS = ["--headless", "--no-sandbox", "--disable-dev-shm-usage", "--hide-scrollbars", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--window-size=1280,800", "--virtual-time-budget=4000"]
HIGHLIGHT = (0xe0, 0x20, 0x1b)


def chromium(url, *extra):
    exe = shutil.which("chromium")
    if not exe:
        sys.exit("replay_test: chromium not found (scripts/setup.sh installs it)")
    return subprocess.run([exe, *FLAGS, *extra, url], capture_output=True, text=True, timeout=180)


def state(page, hash_):
    p = chromium("file://%s#%s" % (page, hash_), "--enable-logging=stderr", "--v=0", "--dump-dom")
    m = re.search(r'<pre id="replay-state">([^<]*)</pre>', p.stdout)
    console = [l for l in p.stderr.splitlines() if ":CONSOLE" in l]
    return (json.loads(m.group(1).replace("&quot;", '"')) if m and m.group(1) else None), console


def png(path):
    """The screenshot's pixels as a function (x, y) -> (r, g, b), decoded by
    tests/picture_test.py's PNG reader."""
    _, _, bpp, rows = png_pixels(path)
    return lambda x, y: tuple(rows[y][x * bpp:x * bpp + 3])


def shot(page, hash_, out):
    if os.path.exists(out):
        os.remove(out)
    chromium("file://%s#%s" % (page, hash_), "--screenshot=" + out)
    if not os.path.exists(out):
        raise AssertionError("no screenshot of %s#%s" % (page, hash_))
    return png(out)


def reddish(c):
    return c[0] > 150 and c[1] < 110 and c[2] < 110 and c[0] - c[1] > 80


def near_highlight(pix, p, r=4):
    return any(reddish(pix(p[0] + dx, p[1] + dy)) for dx in range(-r, r + 1) for dy in range(-r, r + 1))


def check_console(page):
    st, console = state(page, "cycle=302")
    if console or st is None:
        raise AssertionError("console messages %s (state %s)" % (console[:3], st))
    return "the console stays free of messages (state: %d frames)" % st["frames"]


def check_highlight(page, work):
    st, _ = state(page, "cycle=302&view=front")
    if not st or not st["highlighted"]:
        raise AssertionError("cycle 302 highlights no pair: %s" % st)
    pix = shot(page, "cycle=302&view=front", os.path.join(work, "cycle302.png"))
    points = [h[k] for h in st["highlighted"] for k in ("pa", "pb") if h[k]]
    hits = [p for p in points if near_highlight(pix, p)]
    if len(hits) < len(points):
        raise AssertionError("the highlight colour is not where the pair projects: %d of %d points %s, pixels %s"
                             % (len(hits), len(points), points, [pix(*p) for p in points]))
    return points, "cycle 302: the highlight colour at the %d projected points of its pairs" % len(points)


def check_scrub(page, work, points):
    st, _ = state(page, "cycle=100&view=front")
    if not st or st["cycle"] != 100:
        raise AssertionError("the scrub to cycle 100 shows %s" % (st and st["cycle"]))
    pix = shot(page, "cycle=100&view=front", os.path.join(work, "cycle100.png"))
    still = [p for p in points if near_highlight(pix, p)]
    if len(still) == len(points):
        raise AssertionError("after the scrub to cycle 100 the pixels of cycle 302's pair are unchanged")
    return "scrubbed to cycle 100: %d of %d of those points changed" % (len(points) - len(still), len(points))


def check_keys(page):
    st, _ = state(page, "cycle=302&keys=ArrowRight,ArrowRight")
    if not st or st["cycle"] != 304:
        raise AssertionError("two ArrowRight keys from cycle 302 show cycle %s" % (st and st["cycle"]))
    return "two ArrowRight keys step from cycle 302 to 304"


def check_case(case_page):
    st, console = state(case_page, "")
    if console or not st or st["divergence"] is None or st["cycle"] != st["divergence"]:
        raise AssertionError("the case's page does not start at its divergence: %s %s" % (st, console[:2]))
    dom = chromium("file://" + case_page, "--dump-dom").stdout
    if "first divergence" not in dom:
        raise AssertionError("the case's page does not mark its divergence cycle")
    return "the case's page starts at its divergence, cycle %d, and marks it" % st["divergence"]


def write_trace_pages(og, work):
    """The paper's task 3 by `octoguard view`, and by `octoguard run --view`."""
    page, run_page = os.path.join(work, "task3.html"), os.path.join(work, "task3-run.html")
    scene, trace = os.path.join(ROOT, "scenarios/paper/scene.json"), os.path.join(ROOT, "scenarios/paper/task3.csv")
    subprocess.run([og, "view", scene, trace, "-o", page], check=True, capture_output=True)
    r = subprocess.run([og, "run", scene, trace, "--quiet", "--clock", "none", "--view", run_page], capture_output=True,
                       text=True)
    if r.returncode != 1 or not os.path.exists(run_page) or "report hash" not in r.stdout:
        raise AssertionError("run --view: exit %d, %s" % (r.returncode, r.stderr[-300:]))
    return page, run_page


def write_case_page(og, work):
    """`octoguard reproduce --view` of the planted bug's case (tests/inputs)."""
    case = os.path.join(ROOT, "tests", "inputs", "planted-diagonal-skip.case.json")
    case_page = os.path.join(work, "case.html")
    r = subprocess.run([og, "reproduce", case, "--view", case_page], capture_output=True, text=True)
    if r.returncode != 1 or not os.path.exists(case_page):
        raise AssertionError("reproduce --view: exit %d %s" % (r.returncode, r.stderr[-300:]))
    return case_page


def broken(page, work, name, old, new):
    with open(page, encoding="utf-8") as f:
        text = f.read()
    assert old in text, (name, old)
    out = os.path.join(work, "broken-%s.html" % name)
    with open(out, "w", encoding="utf-8") as f:
        f.write(text.replace(old, new, 1))
    return out


def page_data(path):
    """A page's own part: its data block and its script, without three.js
    (which is Debian's and may change with the package)."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    data = re.search(r'<script id="replay-data" type="application/json">(.*?)</script>', text, re.S)
    return data.group(1) if data else None, text[text.rfind("<script>"):]


def check_current(og, work, negative):
    """The showcase pages of docs/replays/ are current: octoguard view writes
    the same data and script again (run in the source tree, so the paths in
    the titles are the same). The negative control compares one scene's page
    with the other's."""
    pairs = [("two_iiwa", "two_iiwa"), ("panda_ur10e", "panda_ur10e")]
    if negative:
        pairs = [("two_iiwa", "panda_ur10e")]
    for scene, committed in pairs:
        out = os.path.join(work, scene + ".html")
        subprocess.run([og, "view", "scenarios/%s/scene.json" % scene, "scenarios/%s/shared.csv" % scene, "-o", out],
                       check=True, capture_output=True, cwd=ROOT)
        if page_data(out) != page_data(os.path.join(ROOT, "docs", "replays", committed + ".html")):
            print("docs/replays/%s.html is stale: octoguard view writes it otherwise now" % committed)
            return 1
        print("ok: docs/replays/%s.html is current" % committed)
    return 0


def main():
    og, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    mode = sys.argv[3] if len(sys.argv) > 3 else "trace"
    os.makedirs(work, exist_ok=True)
    if mode.startswith("current"):
        return check_current(og, work, mode == "current-negative")
    if mode == "case":
        print("ok: " + check_case(write_case_page(og, work)))
        print("PASS view case")
        return 0
    if mode == "trace":
        page, run_page = write_trace_pages(og, work)
        print("ok: " + check_console(page))
        points, msg = check_highlight(page, work)
        print("ok: " + msg)
        print("ok: " + check_scrub(page, work, points))
        print("ok: " + check_keys(page))
        print("ok (run --view): " + check_console(run_page))
        print("ok (run --view): " + check_highlight(run_page, work)[1])
        print("ok (run --view): " + check_keys(run_page))
        print("PASS view")
        return 0
    if mode == "case-negative":
        case_page = write_case_page(og, work)
        check_case(case_page)  # the good page passes
        controls = [("a divergence left unmarked", lambda: check_case(broken(case_page, work, "unmarked", "\"divergence\":{",
                                                                             "\"divergence_unmarked\":{")))]
    else:
        page, _ = write_trace_pages(og, work)
        points, _ = check_highlight(page, work)  # the good page passes; its points are the scrub's reference
        controls = [
            ("a script that throws", lambda: check_console(broken(page, work, "throws", "(function () {\n  \"use strict\";",
                                                                   "(function () {\n  \"use strict\"; null.planted();"))),
            ("another highlight colour", lambda: check_highlight(broken(page, work, "colour", "HIGHLIGHT = 0xe0201b",
                                                                        "HIGHLIGHT = 0x3b7ddd"), work)),
            ("a scrub that goes nowhere", lambda: check_scrub(broken(page, work, "scrub", "function show(idx) {",
                                                                     "function show(idx) { idx = 302;"), work, points)),
            ("keys that do nothing", lambda: check_keys(broken(page, work, "keys", "if (key === \"ArrowRight\") show(k + 1);",
                                                               "if (key === \"ArrowRight\") {}"))),
        ]
    caught = 0
    for name, run in controls:
        try:
            run()
            print("NOT caught: %s" % name)
        except (AssertionError, KeyError, TypeError) as e:
            caught += 1
            print("caught: %s (%s)" % (name, str(e)[:160]))
    print("negative controls: %d of %d caught" % (caught, len(controls)))
    return 0 if caught == len(controls) else 1


if __name__ == "__main__":
    sys.exit(main())
