#!/usr/bin/env bash
# End-to-end check of the vcan test setup: can-utils and python3-can talk over
# a real AF_CAN vcan interface, in both directions.
#
#   tools/vcan-run -- tests/vcan/smoke.sh        (native vcan or UML guest)
#   tests/vcan/smoke.sh [IFACE]                  (vcan already up)
#
# Exits 0 only if every frame is seen where it should be; non-zero if a tool,
# the python3-can module, the interface or a frame is missing.
set -euo pipefail

IFACE=${1:-${VCAN_IFACE:-vcan0}}
PY=/usr/bin/python3            # Debian's python3, where python3-can lives
N_GEN=20                       # frames in the cangen burst

fail() { echo "smoke: FAIL: $*" >&2; exit 1; }
ok() { echo "smoke: ok: $*"; }

# --- prerequisites
for t in candump cansend cangen ip timeout; do
  command -v "$t" >/dev/null || fail "'$t' not found (apt-get install can-utils iproute2 coreutils)"
done
[[ -x $PY ]] || fail "$PY not found"
# (find_spec, not import: importing python-can costs ~1 s in the UML guest)
"$PY" -c 'import importlib.util, sys; sys.exit(importlib.util.find_spec("can") is None)' 2>/dev/null \
  || fail "python3-can is not installed for $PY (apt-get install python3-can)"
ip -d link show dev "$IFACE" >/dev/null 2>&1 || fail "interface $IFACE does not exist"
ip -d link show dev "$IFACE" | grep -qw vcan || fail "$IFACE is not a vcan interface"
ip link show dev "$IFACE" | grep -q '[<,]UP[,>]' || fail "$IFACE is not up"
echo "smoke: $IFACE on $(uname -r) (${VCAN_RUN_MODE:-direct})"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/vcan-smoke.XXXXXX")
dump_pid=""
cleanup() {
  if [[ -n $dump_pid ]]; then kill "$dump_pid" 2>/dev/null || true; wait "$dump_pid" 2>/dev/null || true; fi
  rm -rf -- "$tmp"
}
trap cleanup EXIT

# Number of raw CAN receivers bound to $IFACE (to know when a listener is up).
receivers() {
  cat /proc/net/can/rcvlist_* 2>/dev/null | awk -v d="$IFACE" '$1 == d { n++ } END { print n + 0 }'
}
wait_receivers() {   # wait_receivers MIN
  local i
  for ((i = 0; i < 100; i++)); do
    [[ $(receivers) -ge $1 ]] && return 0
    sleep 0.05
  done
  return 1
}
# wait_dump COUNT PATTERN: until candump logged COUNT lines matching PATTERN
wait_dump() {
  local i
  for ((i = 0; i < 100; i++)); do
    [[ $(grep -c -- "$2" "$tmp/dump" || true) -ge $1 ]] && return 0
    sleep 0.05
  done
  return 1
}

# --- 1. candump in the background, cansend a frame
base=$(receivers)
candump -L "$IFACE" >"$tmp/dump" 2>"$tmp/dump.err" &
dump_pid=$!
if ! wait_receivers $((base + 1)); then
  # No /proc/net/can (or too slow): give candump a moment instead.
  kill -0 "$dump_pid" 2>/dev/null || fail "candump died: $(cat "$tmp/dump.err")"
  sleep 1
fi
cansend "$IFACE" 123#DEADBEEF || fail "cansend $IFACE 123#DEADBEEF"
wait_dump 1 " $IFACE 123#DEADBEEF\$" || fail "candump did not see 123#DEADBEEF (got: $(cat "$tmp/dump"))"
ok "cansend -> candump: 123#DEADBEEF"

# --- 2. cangen burst
cangen "$IFACE" -n "$N_GEN" -g 1 -I 7A5 -L 8 -D i || fail "cangen"
wait_dump "$N_GEN" " $IFACE 7A5#" || fail "candump saw $(grep -c " $IFACE 7A5#" "$tmp/dump" || true) of $N_GEN cangen frames"
ok "cangen -> candump: $N_GEN frames"

# --- 3. python3-can <-> can-utils, and python3-can <-> python3-can
timeout 60 "$PY" - "$IFACE" <<'EOF' || fail "python3-can exchange"
import subprocess, sys
import can

iface = sys.argv[1]
rx = can.Bus(interface="socketcan", channel=iface)
tx = can.Bus(interface="socketcan", channel=iface)

def expect(bus, arb_id, data, extended=False, what=""):
    msg = bus.recv(timeout=5.0)
    if msg is None:
        sys.exit(f"python: no frame received ({what})")
    if (msg.arbitration_id, bytes(msg.data), msg.is_extended_id) != (arb_id, bytes(data), extended):
        sys.exit(f"python: {what}: got {msg}, wanted id={arb_id:X} data={bytes(data).hex()} ext={extended}")
    print(f"smoke: ok: {what}: {msg.arbitration_id:X}#{bytes(msg.data).hex().upper()}")

# can-utils -> python3-can
subprocess.run(["cansend", iface, "321#CAFE"], check=True)
expect(rx, 0x321, b"\xca\xfe", what="cansend -> python3-can")
expect(tx, 0x321, b"\xca\xfe", what="cansend -> python3-can (2nd socket)")

# python3-can -> python3-can (and candump, checked by the shell)
tx.send(can.Message(arbitration_id=0x456, data=[1, 2, 3, 4], is_extended_id=False))
expect(rx, 0x456, b"\x01\x02\x03\x04", what="python3-can -> python3-can")
tx.send(can.Message(arbitration_id=0x1ABCDE0F, data=b"\x55" * 8, is_extended_id=True))
expect(rx, 0x1ABCDE0F, b"\x55" * 8, extended=True, what="python3-can -> python3-can, 29-bit id")

# a socket does not get its own frames back by default
if tx.recv(timeout=0.2) is not None:
    sys.exit("python: sender received its own frame")
rx.shutdown()
tx.shutdown()
EOF
wait_dump 1 " $IFACE 321#CAFE\$" || fail "candump did not see 321#CAFE"
wait_dump 1 " $IFACE 456#01020304\$" || fail "candump did not see python's 456#01020304"
wait_dump 1 " $IFACE 1ABCDE0F#5555555555555555\$" || fail "candump did not see python's extended frame"
ok "python3-can -> candump: 456#01020304, 1ABCDE0F#5555555555555555"

# --- nothing unexpected on the bus
total=$(wc -l <"$tmp/dump")
want=$((1 + N_GEN + 3))
[[ $total -eq $want ]] || fail "candump logged $total frames, expected $want: $(cat "$tmp/dump")"
echo "smoke: PASS ($want frames on $IFACE)"
