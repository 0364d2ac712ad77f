"""Opens a bundle's index.html in headless Chromium (Debian's chromium):
console messages (the page writes none, so any message, an uncaught error
included, is a failure), the rows of the trace matrix in the rendered DOM
(after the page's script ran), and a screenshot."""
import os
import re
import shutil
import subprocess

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--hide-scrollbars"]


class BrowserError(Exception):
    pass


def check_case(html, screenshot=None, timeout=120):
    """The assurance case's page (case.html): its node rows in the rendered
    DOM, the count its script wrote (data-nodes), console messages, a
    screenshot."""
    return check(html, screenshot, timeout, row=r'<tr class="node', attr="data-nodes")


def check(html, screenshot=None, timeout=120, row=r'<tr class="req"', attr="data-requirements"):
    exe = shutil.which("chromium")
    if not exe:
        raise BrowserError("chromium not found (scripts/setup.sh installs it)")
    url = "file://" + os.path.abspath(html)
    p = subprocess.run([exe, *FLAGS, "--enable-logging=stderr", "--v=0", "--dump-dom", url], capture_output=True,
                       text=True, timeout=timeout)
    if p.returncode != 0:
        raise BrowserError("chromium --dump-dom exited %d: %s" % (p.returncode, p.stderr.strip()[-300:]))
    console = [l for l in p.stderr.splitlines() if ":CONSOLE" in l]
    dom = p.stdout
    rows = len(re.findall(row, dom))
    m = re.search(r'<body[^>]*' + attr + r'="(\d+)"', dom)
    script_rows = int(m.group(1)) if m else None
    shot = None
    if screenshot:
        q = subprocess.run([exe, *FLAGS, "--window-size=1400,2400", "--screenshot=" + os.path.abspath(screenshot), url],
                           capture_output=True, text=True, timeout=timeout)
        if q.returncode != 0 or not os.path.exists(screenshot) or os.path.getsize(screenshot) == 0:
            raise BrowserError("chromium --screenshot failed (exit %d)" % q.returncode)
        shot = os.path.basename(screenshot)
    return {"console_messages": console, "rows": rows, "script_rows": script_rows, "screenshot": shot,
            "chromium": subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()}
