#!/usr/bin/python3
"""docs/requirements.md from docs/requirements.toml and docs/safety.toml.

    scripts/requirements.py --write    regenerate the page
    scripts/requirements.py --check    exit 1 when the page is stale (a ctest test)

Runs with Debian's python3 (/usr/bin/python3: python3-jinja2).
"""
import argparse, os, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from evidence_lib import requirements as rq

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--write", action="store_true")
    g.add_argument("--check", action="store_true")
    a = ap.parse_args()
    data = rq.load_or_report("requirements")
    if data is None:
        return 2
    from evidence_lib import safety
    try:
        safety.load_checked(data)
    except (safety.SafetyError, OSError, ValueError) as e:
        print("requirements: %s" % e, file=sys.stderr)
        return 2
    if a.write:
        with open(rq.PAGE, "w", encoding="utf-8") as f:
            f.write(rq.render(data))
        print("requirements: wrote docs/requirements.md (%d requirements)" % len(data["requirement"]))
        return 0
    msg = rq.check_page(data)
    if msg:
        print("requirements: " + msg, file=sys.stderr)
        return 1
    print("requirements: docs/requirements.md is current (%d requirements)" % len(data["requirement"]))
    return 0

if __name__ == "__main__":
    sys.exit(main())
