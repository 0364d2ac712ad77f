"""The evidence bundle's library (scripts/evidence.py, scripts/requirements.py).

It needs Debian's python3 with the packages scripts/setup.sh installs. When
another python3 comes first on the PATH (a virtual environment, pyenv) and
lacks them, the script that imported this package is run again under
/usr/bin/python3, the same arguments kept; without /usr/bin/python3, or when
that one lacks them too, it stops with the list of packages to install."""
import importlib.util
import os
import sys

DEBIAN_PYTHON = "/usr/bin/python3"
# module -> the Debian package that provides it (scripts/setup.sh installs each)
NEEDS = {"jsonschema": "python3-jsonschema", "junitparser": "python3-junitparser", "jinja2": "python3-jinja2",
         "yaml": "python3-yaml", "tomllib": "python3 (3.11 or later)"}


def _missing():
    return [pkg for mod, pkg in NEEDS.items() if importlib.util.find_spec(mod) is None]


def _ensure_interpreter():
    missing = _missing()
    if not missing:
        return
    here = os.path.abspath(sys.executable or "")  # a venv links to the same binary: compare the names
    if os.path.exists(DEBIAN_PYTHON) and here != DEBIAN_PYTHON and sys.argv and sys.argv[0] \
            and os.environ.get("OCTOGUARD_REEXEC") != "1":
        print("octoguard: %s lacks %s; running %s again with %s" % (sys.executable, ", ".join(missing), sys.argv[0],
                                                                    DEBIAN_PYTHON), file=sys.stderr)
        os.environ["OCTOGUARD_REEXEC"] = "1"  # once: a Debian python3 without them must not loop
        os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON] + sys.argv)
    sys.exit("octoguard: %s lacks the Debian packages %s: run `bash scripts/setup.sh` (the scripts run with "
             "Debian's /usr/bin/python3)" % (sys.executable, " ".join(sorted(set(missing)))))


_ensure_interpreter()
