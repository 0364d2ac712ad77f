#!/usr/bin/env bash
# Regenerates the paper's scene, waypoints and task traces (committed output).
set -euo pipefail
cd "$(dirname "$0")/.."
python3 scripts/make_paper_scenario.py
og=./build/release/src/cli/octoguard
d=scenarios/paper
$og interpolate $d/scene.json $d/task1.waypoints.csv -o $d/task1.csv --cycles 1000
$og interpolate $d/scene.json $d/task2.waypoints.csv -o $d/task2.csv --cycles 150
$og interpolate $d/scene.json $d/task3.waypoints.csv -o $d/task3.csv --cycles 2000
