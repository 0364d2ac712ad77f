#!/usr/bin/env python3
"""Catch 2.13's console reporter indents the lines that continue a test or
section name after its first ": "; when that indent leaves no room for the
next word, it loops forever printing the name (the name is printed only on a
failure, so the hang shows exactly when a test catches a bug; in a mutation
run it wrote 78 GB before the disk was full). This check refuses a
TEST_CASE or SECTION name whose first ": " puts that indent past column 60
(the reporter's width is 79; it hangs at about 78, and breaks a long word
by itself).

usage: catch_names.py DIR... [--expect N]  (N: the number of bad names it must find)"""
import os
import re
import sys

NAME = re.compile(r'\b(TEST_CASE|SECTION)\(\s*"((?:[^"\\]|\\.)*)"')
SECTION_INDENT, LIMIT = 2, 60


def bad_names(paths):
    out = []
    for root in paths:
        for dirpath, _, files in os.walk(root):
            if "planted" in dirpath and "planted" not in root:
                continue  # the planted names of the negative control
            for f in sorted(files):
                if not f.endswith((".cpp", ".h")):
                    continue
                path = os.path.join(dirpath, f)
                with open(path, encoding="utf-8", errors="replace") as fh:
                    text = fh.read()
                for m in NAME.finditer(text):
                    name = m.group(2)
                    i = name.find(": ")
                    if i < 0:
                        continue
                    indent = (SECTION_INDENT if m.group(1) == "SECTION" else 0) + i + 2
                    if indent > LIMIT:
                        line = text.count("\n", 0, m.start()) + 1
                        out.append("%s:%d: %s name %r: its first \": \" indents continued lines to column %d"
                                   % (path, line, m.group(1), name, indent))
    return out


def main(argv):
    expect = None
    if "--expect" in argv:
        k = argv.index("--expect")
        expect = int(argv[k + 1])
        argv = argv[:k] + argv[k + 2:]
    bad = bad_names(argv)
    for b in bad:
        print(b)
    if expect is not None:
        ok = len(bad) == expect
        print("%s: found %d bad names, expected %d" % ("ok" if ok else "FAIL", len(bad), expect))
        return 0 if ok else 1
    print("ok: no Catch name wraps past column %d" % LIMIT if not bad else "FAIL: %d names would hang Catch's reporter" % len(bad))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
