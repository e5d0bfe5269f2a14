#!/usr/bin/env bash
# stiction-analyze against numbers known another way.
# Usage: test_analyze.sh STICTION_ANALYZE STICTION_SIM REPO_ROOT
set -euo pipefail
analyze=$1 sim=$2 root=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. A stiction-sim run: the same windows give the same indexes as its summary.
"$sim" -q -c "$root/config/experiments/schedule-knocker.ini" -o "$dir/sk"
"$analyze" --json --csv "$dir/sk/schedule-knocker.csv" -w pi:50:150 -w pi_knocker:150:250 \
  -w proposed_knocker:300:400 >"$dir/a.json"
/usr/bin/python3 - "$dir/sk/summary.json" "$dir/a.json" <<'PY' || fail "CSV indexes differ from stiction-sim's"
import json, sys
want = {w["name"]: w for w in json.load(open(sys.argv[1]))["windows"]}
got = {w["name"]: w for w in json.load(open(sys.argv[2]))["windows"]}
for name, w in want.items():
    for k in ("iae", "ise", "stem_travel", "op_travel", "hold_time_s"):
        a, b = w[k], got[name][k]
        assert abs(a - b) <= 1e-6 * max(1.0, abs(a)), (name, k, a, b)
    assert w["vr"] == got[name]["vr"], (name, "vr", w["vr"], got[name]["vr"])
print("CSV: windows agree with stiction-sim:", ", ".join(f"{n} IAE {w['iae']:.4f} VR {w['vr']}" for n, w in want.items()))
PY

# 2. A candump log of 20 scans at 0.1 s: PV 48.00 % (0x12C0, little endian),
# stem 40.00 % (0x0FA0), OP 50.00 % then 60.00 %: IAE = 2, OP travel = 10.
for k in $(seq 0 19); do
  op=$([[ $k -lt 10 ]] && echo 8813 || echo 7017)
  printf '(%d.%03d) vcan0 181#C012A00F\n' $((k / 10)) $(((k % 10) * 100))
  printf '(%d.%03d) vcan0 201#%s\n' $((k / 10)) $(((k % 10) * 100 + 10)) "$op"
  printf '(%d.%03d) vcan0 123#DEADBEEF\n' $((k / 10)) $(((k % 10) * 100 + 20))  # unrelated
done >"$dir/log.txt"
"$analyze" --json --candump "$dir/log.txt" -c "$root/config/can/closed-loop.ini" >"$dir/c.json"
/usr/bin/python3 - "$dir/c.json" <<'PY' || fail "candump indexes are not the known ones"
import json, sys
r = json.load(open(sys.argv[1]))
w = r["windows"][0]
assert r["samples"] == 20, r["samples"]
assert abs(r["ts"] - 0.1) < 1e-9, r["ts"]
assert abs(w["iae"] - 2.0) < 1e-9, w["iae"]
assert abs(w["op_travel"] - 10.0) < 1e-9, w["op_travel"]
assert w["stem_travel"] == 0 and w["vr"] == 0, w
print("candump: 20 samples, IAE 2.0, OP travel 10: as built")
PY
# 3. Errors name the file and line.
printf 't,sp,pv,op\n0,50,49,10\n0.1,50,x,10\n' >"$dir/bad.csv"
if "$analyze" --csv "$dir/bad.csv" 2>"$dir/err"; then fail "a bad CSV was accepted"; fi
grep -q "bad.csv:3: \"x\" is not a number" "$dir/err" || fail "error text: $(cat "$dir/err")"
echo "errors: $(cat "$dir/err")"
