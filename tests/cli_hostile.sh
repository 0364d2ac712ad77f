#!/usr/bin/env bash
# End-to-end checks of the command line against hostile input.
#   tests/cli_hostile.sh OCTOGUARD SOURCE_DIR WORK_DIR CASE
# Each CASE runs the command as a user would and checks the exit code and
# the words of the message; it prints what it saw and exits non-zero when a
# check fails.
set -u
og=$1 src=$2 work=$3 case=$4
paper=$src/scenarios/paper
inputs=$src/tests/inputs
mkdir -p "$work"
cd "$work" || exit 2
fail=0
expect() {  # expect RC PATTERN FILE: exit code and an extended regex in FILE
  local want=$1 pattern=$2 file=$3
  if [ "$rc" != "$want" ]; then echo "FAIL [$case]: exit code $rc, expected $want"; fail=1; fi
  if ! grep -Eq -- "$pattern" "$file"; then echo "FAIL [$case]: no /$pattern/ in:"; head -c 2000 "$file"; fail=1; fi
}
waypoints() {  # a waypoint file for the paper scene with the given extra column text
  local header="left/j1,left/j2,left/j3,left/j4,left/j5,left/j6,left/j7,right/j1,right/j2,right/j3,right/j4,right/j5,right/j6,right/j7"
  printf '%s%s\n0,0,0,0,0,0,0,0,0,0,0,0,0,0%s\n0.1,0,0,0,0,0,0,0,0,0,0,0,0,0%s\n' "$header" "$1" "$2" "$2"
}
case $case in
  deadline)  # M6 end to end: a 1 ns compute budget makes every real cycle late; --clock none checks none
    sed 's/"cycle_s": 0.03,/"cycle_s": 0.03, "compute_budget_s": 1e-9,/' "$paper/scene.json" >tight.json
    grep -q compute_budget_s tight.json || { echo "FAIL [$case]: the scene edit did not apply"; fail=1; }
    "$og" run tight.json "$paper/task1.csv" >out.txt 2>&1; rc=$?
    expect 1 'cycle [0-9]+  deadline  -  the cycle.s computation took longer than its deadline: .* s > deadline 1e-09 s' out.txt
    expect 1 'events: imminent-collision 0, .*, deadline [1-9][0-9]*$' out.txt
    "$og" run tight.json "$paper/task1.csv" --clock none >none.txt 2>&1; rc=$?
    expect 0 'events: imminent-collision 0, .*, deadline 0$' none.txt
    "$og" run "$paper/scene.json" "$paper/task1.csv" --format jsonl -q --clock none >paper.jsonl 2>&1; rc=$?
    expect 0 '"deadline":0,' paper.jsonl ;;
  budget)  # the compute budget: the bound per operation, the cost model, prediction >= measured (X8, M6)
    python3 - "$paper/scene.json" tight.json <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["octree"]["node_budget"] = 128
s["octree"]["entry_budget"] = 256
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
    "$og" budget tight.json --cycles 300 --rounds 2 >out.txt 2>&1; rc=$?
    expect 0 'compute budget: timing.compute_budget_s >= [0-9.e-]+ s covers the scene.s bound on this machine' out.txt
    for row in 'cell tests' 'pair tests' 'decision tests' 'neighbour look-ups' 'node visits' 'splits and merges' \
               'membership changes' 'queue pops' 'entry reads' 'work units'; do
      grep -Eq "^  $row +[0-9]+$" out.txt || { echo "FAIL [$case]: no row '$row'"; fail=1; }
    done
    python3 - out.txt <<'PY' || { echo "FAIL [$case]: a prediction below the measured worst cycle"; fail=1; }
import re, sys
t = open(sys.argv[1]).read()
worst = float(re.search(r"worst ([0-9.]+) us \(after the first\)", t).group(1))
step, scene = map(float, re.search(r"predicted worst cycle +([0-9.]+) us .*?, ([0-9.]+) us", t).groups())
assert worst > 0 and step >= worst and scene >= step, (worst, step, scene)
PY
    # A declared compute budget below the prediction: exit 1, said so.
    sed 's/"cycle_s": 0.03,/"cycle_s": 0.03, "compute_budget_s": 1e-9,/' tight.json >low.json
    "$og" budget low.json --cycles 50 --rounds 1 >low.txt 2>&1; rc=$?
    expect 1 'declared compute_budget_s 1e-09 s: BELOW the prediction' low.txt
    # A calibration trace that does not fit the scene: exit 2, located.
    printf 'time_s,nosuch\n0,0\n' >bad.csv
    "$og" budget tight.json --trace bad.csv >bad.txt 2>&1; rc=$?
    expect 2 'bad.csv' bad.txt ;;
  attached-twice)  # one object on two links: refused with both, exit 2 (it used to be accepted, the second winning)
    python3 - "$paper/scene.json" twice.json <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
box = s["objects"][-1]["name"]
s["attachments"] = [{"object": box, "robot": "left", "link": "link7"}, {"object": box, "robot": "right", "link": "link7"}]
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
    "$og" run twice.json "$paper/task1.csv" --clock none >out.txt 2>&1; rc=$?
    expect 2 'twice.json: attachments\[1\]\.object.*is attached twice: attachments\[0\] attaches it to "left/link7" and this entry to "right/link7"' out.txt ;;
  import-velocity)  # a URDF's placeholder velocity: imported with a note, the scene refused until a bound is given
    cat >r.urdf <<'XML'
<?xml version="1.0"?>
<robot name="r">
<link name="a"/>
<link name="b"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
<joint name="head_pan" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
<limit lower="-1" upper="1" velocity="10000" effort="1"/></joint>
</robot>
XML
    "$og" import r.urdf -o r.json >out.txt 2>&1; rc=$?
    expect 0 'note: joint "head_pan": velocity limit 10000 rad/s is not used for the speed bound \(a placeholder' out.txt
    grep -q '"velocity": null' r.json || { echo "FAIL [$case]: r.json has no \"velocity\": null"; fail=1; }
    "$og" check r.json >out2.txt 2>&1; rc=$?
    expect 2 'joints "head_pan" have no usable velocity limit .*give the robot max_speed_mps in the scene, or import with --joint-velocity NAME=V' out2.txt
    "$og" import r.urdf --joint-velocity head_pan=2 -o r2.json >out3.txt 2>&1; rc=$?
    expect 0 'written to r2.json' out3.txt
    "$og" check r2.json >out4.txt 2>&1; rc=$?
    expect 0 'r2.json' out4.txt
    "$og" import r.urdf --joint-velocity head_pan=fast -o r3.json >out5.txt 2>&1; rc=$?
    expect 2 'joint-velocity "head_pan=fast": expected NAME=V' out5.txt ;;
  unknown-subcommand)
    "$og" frobnicate >out.txt 2>&1; rc=$?
    expect 2 'unknown subcommand "frobnicate" \(expected one of: .*run' out.txt ;;
  scene-and-trace-swapped)
    "$og" run "$paper/task1.csv" "$paper/scene.json" >out.txt 2>&1; rc=$?
    expect 2 'this looks like a CSV trace: the order is' out.txt ;;
  jsonl-hostile-names)
    printf 'time_s,arm "one" \\ \xc3\xa9/j1\n0,0\n0.01,0.004\n0.02,0.008\n' >hostile.csv
    "$og" run "$inputs/hostile-names.json" hostile.csv --format jsonl --clock none >out.jsonl 2>err.txt; rc=$?
    expect 1 '"summary":true' out.jsonl
    python3 - out.jsonl <<'PY' || { echo "FAIL [$case]: the JSON Lines output does not parse as UTF-8 JSON"; fail=1; }
import json, sys
lines = open(sys.argv[1], encoding="utf-8").read().splitlines()
objs = [json.loads(l) for l in lines]  # raises on any line that is not JSON
hits = [o for o in objs if o.get("kind") == "imminent-collision"]
assert hits, "no imminent collision parsed"
assert hits[0]["b"] == 'the "big" table \\ \U0001F600', hits[0]
assert hits[0]["a"] == 'arm "one" \\ \u00e9/l"1', hits[0]
assert objs[-1]["summary"] is True and objs[-1]["first_collision"].startswith('arm "one"')
print(f"parsed {len(objs)} JSON lines, {len(hits)} collisions")
PY
    ;;
  trace-time)
    printf 'time_s,arm/j1\n100,0\n100.01,0\n' >late.csv
    printf '{"workspace":{"origin_m":[-4,-4,-4],"edge_m":8},"timing":{"cycle_s":0.01},"robots":[{"name":"arm","max_speed_mps":0.5,"links":[{"name":"base"},{"name":"l1","primitives":[{"type":"capsule","a_m":[0,0,0],"b_m":[1,0,0],"radius_m":0.05}]}],"joints":[{"name":"j1","type":"revolute","parent":"base","child":"l1","axis":[0,0,1],"lower":-3,"upper":3,"velocity":0.5}]}],"objects":[{"name":"post","pose":{"xyz_m":[0.5,0,0]},"shape":{"type":"sphere","center_m":[0,0,0],"radius_m":0.1}}]}' >late.json
    "$og" run late.json late.csv >out.txt 2>&1; rc=$?
    expect 1 'first imminent collision: cycle 0 \(t = 100\.000 s, the trace.s time\)' out.txt
    expect 1 'gap -?[0-9.]+ m, required separation [0-9.]+ m' out.txt ;;
  first-pose-overlap-and-check)
    printf 'arm/j1,arm/j2,arm/j3\n0,0,0\n0.001,0,0\n' >still.csv
    "$og" run "$inputs/always-overlap.json" still.csv --clock none >out.txt 2>err.txt; rc=$?
    expect 1 'note: 1 incompatible pair already overlaps in the first pose' err.txt
    "$og" check "$inputs/always-overlap.json" --samples 200 >check.txt 2>&1; rc=$?
    expect 1 '"compatible": \[\["arm/l1", "arm/l3"\]\]' check.txt
    expect 1 'incompatible pairs that overlap in the home pose' check.txt ;;
  interpolate-bad-holds)
    for hold in -5 nan abc 1e9; do
      waypoints ",hold_s" ",$hold" >w.csv
      "$og" interpolate "$paper/scene.json" w.csv -o out.csv >out.txt 2>&1; rc=$?
      expect 2 "w.csv:2: hold_s = \"$hold\" is not a pause in seconds" out.txt
      [ -e out.csv ] && { echo "FAIL [$case]: a half-written out.csv was left"; fail=1; }
    done ;;
  interpolate-duplicate-column)
    waypoints ",left/j3" ",0" >w.csv
    "$og" interpolate "$paper/scene.json" w.csv -o out.csv >out.txt 2>&1; rc=$?
    expect 2 'w.csv:1: column "left/j3" appears twice' out.txt ;;
  interpolate-missing-folder)
    "$og" interpolate "$paper/scene.json" "$paper/task1.waypoints.csv" -o no/such/dir/out.csv >out.txt 2>&1; rc=$?
    expect 2 'no/such/dir/out.csv: cannot write the file: No such file or directory' out.txt ;;
  interpolate-write-fails)
    # A file size limit of 1 block: the write fails (EFBIG) and is reported.
    (trap '' XFSZ; ulimit -f 1; exec "$og" interpolate "$paper/scene.json" "$paper/task3.waypoints.csv" -o big.csv) >out.txt 2>&1; rc=$?
    expect 2 'big.csv: writing the trace failed: File too large' out.txt ;;
  run-output-closed)
    "$og" run "$paper/scene.json" "$paper/task1.csv" --clock none >&- 2>out.txt; rc=$?
    expect 2 'writing the report failed' out.txt ;;
  reproduce-bad-config)
    sed 's/"min_edge_m": "0x1p+0"/"min_edge_m": "0x1.8p+0"/' "$src/tests/regression/guard-off-P3-with-guard.json" >bad.json
    "$og" reproduce bad.json >out.txt 2>&1; rc=$?
    expect 2 'bad.json: config \(line 5\): index min_edge_m must be root_edge_m / 2\^k' out.txt ;;
  reproduce-kind-change)  # a move that turns a sphere into a box: bad input (exit 2, located), not a core divergence (exit 1)
    python3 - "$src/tests/regression/guard-off-P3-with-guard.json" kind.json <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
mv = c["steps"][0][0]
assert c["primitives"][mv["id"]]["shape"]["kind"] == "sphere"
a = mv["shape"]["a"]
mv["shape"] = {"kind": "box", "a": a, "half": ["0x1p-4", "0x1p-4", "0x1p-4"],
               "R": ["0x1p+0", "0x0p+0", "0x0p+0", "0x0p+0", "0x1p+0", "0x0p+0", "0x0p+0", "0x0p+0", "0x1p+0"],
               "radius": "0x0p+0"}
json.dump(c, open(sys.argv[2], "w"), indent=1)
PY
    "$og" reproduce kind.json >out.txt 2>&1; rc=$?
    expect 2 'kind.json: steps\[0\]\[0\]\.shape \(line [0-9]+\): primitive 0 is a sphere: a move keeps a primitive.s kind \(it cannot become a box\)' out.txt ;;
  streaming-memory)
    # A 105 MB trace through a process limited to 40 MB of address space:
    # interpolate writes it and run replays it, each as it goes.
    (ulimit -v 40000; exec "$og" interpolate "$paper/scene.json" "$paper/task3.waypoints.csv" -o big.csv --cycles 1000000) >out.txt 2>&1; rc=$?
    expect 0 'interpolate: 3 waypoints -> 1000000 cycles' out.txt
    size=$(stat -c %s big.csv 2>/dev/null || echo 0)
    [ "$size" -gt 100000000 ] || { echo "FAIL [$case]: trace is only $size bytes"; fail=1; }
    (ulimit -v 40000; exec "$og" run "$paper/scene.json" big.csv -q --clock none) >out.txt 2>&1; rc=$?
    expect 1 'summary: 1000000 cycles' out.txt
    echo "trace $size bytes replayed under a 40 MB address-space limit"
    rm -f big.csv ;;
  *) echo "unknown case $case"; exit 2 ;;
esac
[ $fail -eq 0 ] && echo "PASS [$case]"
exit $fail
