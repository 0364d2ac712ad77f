#!/usr/bin/python3
"""Wraps the prose lines of a Markdown page at 100 columns (scripts/bench.sh
runs the generated benchmark page through it): table rows, code blocks,
headings and lines of at most 100 characters are kept as they are; a long
list item keeps its marker and indents its continuation.

    scripts/mdwrap.py FILE    (rewritten in place)"""
import re
import sys
import textwrap


def wrap(text, width=100):
    out, code = [], False
    for line in text.split("\n"):
        if line.startswith("```"):
            code = not code
        if code or len(line) <= width or line.lstrip().startswith(("|", "#", "<!--")):
            out.append(line)
            continue
        lead = re.match(r"\s*(?:[-*] |\d+\. )?", line).group(0)
        out += textwrap.wrap(line[len(lead):], width, initial_indent=lead, subsequent_indent=" " * len(lead),
                             break_long_words=False, break_on_hyphens=False)
    return "\n".join(out)


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        text = f.read()
    with open(sys.argv[1], "w", encoding="utf-8") as f:
        f.write(wrap(text))
