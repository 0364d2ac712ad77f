#!/usr/bin/python3
"""docs/requirements.md from docs/requirements.toml and docs/safety.toml.

    scripts/requirements.py --write    regenerate the page
    scripts/requirements.py --check    exit 1 when the page is stale (a ctest test)
    scripts/requirements.py --outdated exit 1 when a requirement changed since its links were reviewed
    scripts/requirements.py --review REQ-ID ...   record the reviewed fingerprints (docs/reviewed.toml)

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
    g.add_argument("--outdated", action="store_true",
                   help="exit 1 when a requirement's fingerprint is not the reviewed one (its links are OUTDATED)")
    g.add_argument("--review", nargs="+", metavar="REQ-ID",
                   help="record the current fingerprints of these requirements (or: all) as reviewed (docs/reviewed.toml)")
    a = ap.parse_args()
    data = rq.load_or_report("requirements")
    if data is None:
        return 2
    from evidence_lib import safety
    try:
        sdata = safety.load_checked(data)
    except (safety.SafetyError, OSError, ValueError) as e:
        print("requirements: %s" % e, file=sys.stderr)
        return 2
    if a.review:
        try:
            done = safety.write_reviewed(data, sdata, None if a.review == ["all"] else a.review)
        except safety.SafetyError as e:
            print("requirements: %s" % e, file=sys.stderr)
            return 2
        print("requirements: recorded the reviewed fingerprints of %s in docs/reviewed.toml" % ", ".join(done))
        return 0
    if a.outdated:
        old = safety.outdated(data, sdata, safety.load_reviewed())
        for rid, (now, was) in old.items():
            print("requirements: %s is OUTDATED: fingerprint %s, reviewed %s; check its links, then "
                  "scripts/requirements.py --review %s" % (rid, now, was or "never", rid), file=sys.stderr)
        if old:
            return 1
        print("requirements: every requirement's fingerprint is the reviewed one (%d)" % len(data["requirement"]))
        return 0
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
