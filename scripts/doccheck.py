#!/usr/bin/python3
"""Documentation that is tested: links and command lines of the Markdown.

    scripts/doccheck.py links                every relative link and anchor resolves
    scripts/doccheck.py commands OCTOGUARD   every `octoguard ...` command line parses
                                             against the real command's options
    scripts/doccheck.py manual               the pages read as a manual: no tracker
                                             words, an opening, no overlong line

Pages: README.md, CHANGELOG.md, docs/*.md, proofs/*.md. A link is relative
when it names no scheme (http:, https:, mailto:); it must name a file or
folder that exists, and its #anchor a heading of the Markdown page it names
(GitHub's rule: lower case, punctuation dropped, spaces to hyphens, -N for
repeats). A repository path in a code span (`docs/formats.md`,
`scripts/bench.sh`) must exist too. A command line is `octoguard SUB ...` in a code span or block; SUB
must be a subcommand of the built command and each --option one of SUB's
(from `octoguard SUB --help`).

The manual check, over README.md, docs/*.md and proofs/*.md (CHANGELOG.md
keeps the history and is exempt from the first rule):
- no tracker words: "issue N", "issue #N", "#N" after "issue(s)", a stop
  ("this stop", "stop N", "last stop"), "session", a run letter ("run A" to
  "run G"); an upstream project's issue (llvm #109940, FCL #568) is not ours
  and is allowed;
- each page opens, after its title (and a generated page's comment), with a
  paragraph: what it is for and who reads it, not a table, code or heading;
- no Markdown line outside a generated table runs past 300 characters (a
  generated table: a table row between "<!-- ...:begin" and "...:end -->"
  markers, or on a page that says it is generated in its first five lines).

Exit 1 with every problem listed. With
--pages FILE..., only those pages (the negative controls use it). Runs with
Debian's python3, standard library only."""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def pages():
    out = [os.path.join(ROOT, p) for p in ("README.md", "CHANGELOG.md") if os.path.exists(os.path.join(ROOT, p))]
    for d in ("docs", "proofs"):
        folder = os.path.join(ROOT, d)
        out += sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.endswith(".md"))
    return out


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[`*_]", "", s)
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(path):
    seen, out = {}, set()
    in_code = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("```"):
                in_code = not in_code
                continue
            m = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
            if m and not in_code:
                base = slug(m.group(1))
                n = seen.get(base, 0)
                seen[base] = n + 1
                out.add(base if n == 0 else "%s-%d" % (base, n))
            for a in re.findall(r'<a\s+(?:name|id)="([^"]+)"', line):
                out.add(a)
    return out


PATH = r"(?:docs|scripts|src|include|tests|proofs|scenarios|bench|fuzz|examples|\.github|\.ci|\.clusterfuzzlite)/[\w./-]+"
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]]*\]\(([^)\s]+)\)")


def check_links(files):
    problems = []
    for page in files:
        rel = os.path.relpath(page, ROOT)
        in_code = False
        with open(page, encoding="utf-8") as f:
            for ln, line in enumerate(f, 1):
                if line.startswith("```"):
                    in_code = not in_code
                    continue
                if in_code:
                    continue
                # A repository path in a code span names a file that must exist.
                for sp in re.findall(r"`([^`\s]+)`", line):
                    sp = sp.rstrip(".,:;)")
                    # Placeholders (an upper-case segment: NAME, TARGET) name no file.
                    if re.fullmatch(PATH, sp) and not re.search(r"[<>*{}$]|\.\.\.|(^|/)[A-Z][A-Z_]*(\.|/|$)", sp):
                        if not os.path.exists(os.path.join(ROOT, sp.split(":")[0].split("#")[0])):
                            problems.append("%s:%d: `%s`: no such file or folder in the repository" % (rel, ln, sp))
                for m in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
                    target = m.group(1) or m.group(2)
                    if re.match(r"[a-z][a-z0-9+.-]*:", target):
                        continue
                    path, _, anchor = target.partition("#")
                    dest = page if not path else os.path.normpath(os.path.join(os.path.dirname(page), path))
                    if not os.path.exists(dest):
                        problems.append("%s:%d: link %s: no such file %s" % (rel, ln, target, os.path.relpath(dest, ROOT)))
                        continue
                    if anchor and dest.endswith(".md") and anchor not in anchors(dest):
                        problems.append("%s:%d: link %s: %s has no heading with the anchor #%s"
                                        % (rel, ln, target, os.path.relpath(dest, ROOT), anchor))
    return problems


def command_lines(page):
    """(line number, text) of each `octoguard ...` in a code span or block."""
    out, in_code = [], False
    with open(page, encoding="utf-8") as f:
        lines = f.read().split("\n")
    for ln, line in enumerate(lines, 1):
        if line.lstrip().startswith("```"):
            in_code = not in_code
            continue
        spans = [line] if in_code else re.findall(r"`([^`]*)`", line)
        for sp in spans:
            for m in re.finditer(r"(?:^|[\s;&|(])(?:\S*/)?octoguard\s+([a-z][\w-]*)((?:\s+[^\s;&|)#]+)*)", sp):
                out.append((ln, m.group(1), m.group(2)))
    return out


def options_of(exe, sub, cache):
    if sub not in cache:
        p = subprocess.run([exe, sub, "--help"], capture_output=True, text=True)
        cache[sub] = None if p.returncode != 0 else set(re.findall(r"(--[a-z][\w-]*)", p.stdout)) | {"--help", "-h"}
    return cache[sub]


def check_commands(files, exe):
    p = subprocess.run([exe, "--help"], capture_output=True, text=True)
    subs = set(re.findall(r"^\s{2}([a-z][\w-]*)\s{2,}", p.stdout, re.M))
    if not subs:
        return ["%s --help lists no subcommand" % exe], 0
    problems, seen, cache = [], 0, {}
    for page in files:
        rel = os.path.relpath(page, ROOT)
        for ln, sub, rest in command_lines(page):
            if sub in ("is", "and", "the", "reads", "writes", "prints", "itself", "command", "commands"):  # prose
                continue
            seen += 1
            if sub not in subs:
                problems.append("%s:%d: octoguard %s: no such subcommand (%s)" % (rel, ln, sub, ", ".join(sorted(subs))))
                continue
            opts = options_of(exe, sub, cache)
            for o in re.findall(r"(?:^|\s)(--[a-z][\w-]*)", rest):
                if opts is not None and o not in opts:
                    problems.append("%s:%d: octoguard %s %s: no such option of %s" % (rel, ln, sub, o, sub))
    return problems, seen


TRACKER = re.compile(r"\bissues?\s+#?\d+|(?<![\w-])(?:this|last|next|that|earlier|previous)\s+stops?\b|\bstops?\s+\d+\b"
                     r"|\bsessions?\b|(?-i:\b[Rr]uns?\s+[A-G]\b)(?![\w-])", re.IGNORECASE)
MAX_LINE = 300


def generated_page(lines):
    return any("generated" in l.lower() and ("do not edit" in l.lower() or "scripts/" in l) for l in lines[:5])


def check_manual(files):
    problems = []
    for path in files:
        rel = os.path.relpath(path, ROOT)
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        changelog = os.path.basename(path) == "CHANGELOG.md"
        gen_page = generated_page(lines)
        in_gen = in_code = False
        for ln, line in enumerate(lines, 1):
            if re.search(r"<!--.*:begin\b", line):
                in_gen = True
            if line.startswith("```"):
                in_code = not in_code
            if not changelog:
                for m in TRACKER.finditer(line):
                    problems.append("%s:%d: tracker words %r: say what holds now; history goes in CHANGELOG.md"
                                    % (rel, ln, m.group(0)))
            table_row = line.lstrip().startswith("|")
            if len(line) > MAX_LINE and not ((in_gen or gen_page) and table_row):
                problems.append("%s:%d: a line of %d characters (at most %d outside a generated table)"
                                % (rel, ln, len(line), MAX_LINE))
            if re.search(r":end\b.*-->", line):
                in_gen = False
        # The opening: the first block after the title (and a leading comment) is prose.
        k = 0
        while k < len(lines) and (not lines[k].strip() or lines[k].lstrip().startswith("<!--")
                                  or (k > 0 and lines[k - 1].lstrip().startswith("<!--") and "-->" not in lines[k - 1]
                                      and not lines[k].startswith("#"))):
            k += 1
        if k >= len(lines) or not lines[k].startswith("# "):
            problems.append("%s:1: the page does not start with a title (# ...)" % rel)
            continue
        k += 1
        while k < len(lines) and not lines[k].strip():
            k += 1
        first = lines[k] if k < len(lines) else ""
        if not first or first.lstrip()[:1] in ("#", "|", "`", "<", "-", "*", ">", "!") or first.startswith("    "):
            problems.append("%s:%d: the page opens with %r, not with a paragraph saying what it is for and who reads it"
                            % (rel, k + 1, first[:40]))
    return problems


def manual_pages():
    return [p for p in pages() if os.path.basename(p) != "CHANGELOG.md"] + [os.path.join(ROOT, "CHANGELOG.md")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=("links", "commands", "manual"))
    ap.add_argument("octoguard", nargs="?")
    ap.add_argument("--pages", nargs="+")
    a = ap.parse_args()
    files = [os.path.abspath(p) for p in a.pages] if a.pages else pages()
    if a.what == "links":
        problems, n = check_links(files), len(files)
        summary = "every relative link and anchor of %d pages resolves" % n
    elif a.what == "manual":
        problems = check_manual(files)
        summary = "%d pages read as a manual: no tracker words, each opens with its purpose, no overlong line" % len(files)
    else:
        if not a.octoguard:
            ap.error("commands needs the octoguard executable")
        problems, n = check_commands(files, a.octoguard)
        summary = "%d command lines of %d pages parse against the command's options" % (n, len(files))
    for p in problems:
        print("doccheck: " + p)
    if problems:
        print("doccheck: %d problem(s)" % len(problems))
        return 1
    print("doccheck: " + summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
