#!/usr/bin/env bash
# Installs every Debian package octoguard needs to build and test.
# Idempotent: packages already installed are skipped; apt-get update runs only
# when something is missing. Safe to run repeatedly (the README commands do).
set -euo pipefail

PACKAGES=(
  cmake ninja-build ccache g++ pkg-config
  libeigen3-dev          # core: linear algebra
  libcgal-dev            # oracle: exact geometry (pulls GMP, MPFR, Boost)
  librapidcheck-dev      # properties
  catch2                 # unit tests (v2)
  clang libclang-rt-14-dev  # libFuzzer targets
  nlohmann-json3-dev     # scene files, reports
  liburdfdom-dev libconsole-bridge-dev libtinyxml2-dev libassimp-dev  # robots from URDF/SRDF and their meshes (octoguard::urdf); console_bridge: urdfdom's log handler, checked by the URDF tests
  libcli11-dev           # command line
  libbenchmark-dev       # benchmarks
  python3                # benchmark shares, campaign script
  libfcl-dev libbullet-dev  # benchmark peers (optional at build time; never in the library)
  gnuplot-nox valgrind   # benchmark plots and the instruction profile
  libz3-dev z3 cvc5      # machine-checked proof obligations (proofs/README.md)
  zip unzip              # ClusterFuzzLite seed corpora (.clusterfuzzlite/build.sh, fuzz:clusterfuzzlite-build)
  gcovr                  # coverage
  time                   # GNU time: peak memory in the benchmark (scripts/bench_memory.py)
  # The evidence bundle (scripts/evidence.py, docs/evidence.md):
  clang-19 llvm-19 libclang-rt-19-dev  # MC/DC coverage (-fcoverage-mcdc, llvm-cov-19)
  python3-jsonschema python3-junitparser python3-jinja2  # bundle schema, JUnit merge, index.html
  chromium               # index.html opened headless by a test (screenshot in the bundle)
  libjs-three            # three.js, inlined in the replay pages (octoguard view; docs/formats.md)
  graphviz python3-yaml  # the assurance case: its SVG (dot) and its gsn2x YAML (docs/safety.toml)
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-matplotlib python3-hypothesis  # the Python module, its example and properties (docs/python.md)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
