#!/usr/bin/python3
"""Independent peers against the real stictiond on vcan: PV frames from cansend
(can-utils) and from python3-can, a set-point/mode command from python3-can; the
OP and status frames read back with candump: IDs, values, the scan rate (10
frames/s at 100 ms, no gaps). Exit 77 (skipped) without vcan.

  tools/vcan-run -- /usr/bin/python3 tests/vcan/peers_test.py --stictiond B/src/daemon/stictiond \
      --plant B/sim/can_plant/stiction-plant --config config/can/closed-loop.ini
"""
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vcan_lib as v  # noqa: E402

a = v.args()
v.require_vcan()
import can  # noqa: E402  (after the skip check: importing it is slow in the UML guest)

wd = v.workdir()
cfg = v.config_for(a.config, wd)
c = v.Checks("peers")
DURATION = 10.0
dump = v.Candump(wd, [0x181, 0x201, 0x301, 0x381])
daemon, status_path = v.start_daemon(a.stictiond, cfg, wd, DURATION)
time.sleep(1.0)

# 1. cansend: PV 40.00 % (0x0FA0), stem 30.00 % (0x0BB8), every 100 ms for 3 s
t0 = time.monotonic()
n_cansend = 0
while time.monotonic() - t0 < 3.0:
    subprocess.run(["cansend", v.iface(), "181#A00FB80B"], check=True)
    n_cansend += 1
    time.sleep(max(0.0, t0 + 0.1 * n_cansend - time.monotonic()))

# 2. python3-can: PV 45.00 % (0x1194) every 100 ms for 3 s, and a command:
#    SP 47.50 % (0x128E), mode 1 (pi)
bus = can.Bus(interface="socketcan", channel=v.iface())
bus.send(can.Message(arbitration_id=0x301, data=[0x8E, 0x12, 0x01], is_extended_id=False))
# (a plain loop: the UML guest has no CAN_BCM for python-can's send_periodic)
msg = can.Message(arbitration_id=0x181, data=[0x94, 0x11, 0xB8, 0x0B], is_extended_id=False)
t1 = time.monotonic()
n_python = 0
while time.monotonic() - t1 < 3.0:
    bus.send(msg)
    n_python += 1
    time.sleep(max(0.0, t1 + 0.1 * n_python - time.monotonic()))
bus.shutdown()
status = v.finish_daemon(daemon, status_path, wd, timeout=DURATION + 30)
dump.stop()

frames = dump.frames()
op = [(t, d) for t, i, d in frames if i == 0x201]
st = [(t, d) for t, i, d in frames if i == 0x381]
pv = [(t, d) for t, i, d in frames if i == 0x181]
loop = status["loops"][0]
cnt = loop["counters"]
print(f"candump: {len(op)} OP frames, {len(st)} status frames, {len(pv)} PV frames")

c.check(all(len(d) == 2 for _, d in op), "every OP frame (0x201) has 2 bytes")
c.check(all(len(d) == 3 for _, d in st), "every status frame (0x381) has 3 bytes")
c.check(all(0 <= v.u16(d, 0) <= 10000 for _, d in op), "OP values within 0..100.00 %")
c.check(len(pv) >= n_cansend + n_python, f"candump saw the peers' PV frames ({len(pv)})")
span = op[-1][0] - op[0][0]
rate = (len(op) - 1) / span if span > 0 else 0
gaps = [b[0] - a_[0] for a_, b in zip(op, op[1:])]
c.check(abs(len(op) - DURATION * 10) <= 2, f"{len(op)} OP frames in {DURATION:g} s of scans")
c.check(abs(rate - 10.0) < 0.1, f"OP frame rate {rate:.3f}/s (scan 100 ms)")
c.check(max(gaps) < 0.15 and min(gaps) > 0.05,
        f"no gaps: OP frame intervals {min(gaps) * 1e3:.1f}..{max(gaps) * 1e3:.1f} ms")
c.check(len(st) == len(op), "one status frame per OP frame")
states = [d[0] for _, d in st]
c.check(states[0] == 4 and (v.u16(st[0][1], 1) & 1) == 1, "FAILSAFE with flag 1 before any PV")
c.check(1 in states and any(s == 1 and (v.u16(d, 1) & 1) == 0 for (_, d), s in zip(st, states)),
        "PI with flags 0 once PV frames flow")
# While PV 40 < SP 50 in PI, the OP rises (integral action) scan by scan.
first_pi = next(i for i, s in enumerate(states) if s == 1)
ops = [v.u16(d, 0) for _, d in op[first_pi:first_pi + 15]]
c.check(all(b >= a_ for a_, b in zip(ops, ops[1:])) and ops[-1] > ops[0],
        f"OP rises while PV < SP: {ops[0] / 100:.2f} -> {ops[-1] / 100:.2f} %")
c.check(abs(loop["sp"] - 47.5) < 1e-9, f"python3-can set point applied (sp {loop['sp']})")
c.check(loop["mode"] == "pi", "mode command applied")
c.check(abs(loop["pv"] - 45.0) < 1e-9 or loop["state"] == "FAILSAFE", f"last PV {loop['pv']}")
c.check(cnt["pv_frames"] >= n_cansend + n_python, f"daemon counted {cnt['pv_frames']} PV frames")
c.check(cnt["rx_malformed"] == 0 and cnt["rx_out_of_range"] == 0, "no rejected frames")
c.check(cnt["tx_frames"] == len(op) + len(st), f"tx_frames {cnt['tx_frames']} = frames candump saw")
c.check(status["daemon"]["overruns"] == 0, "no overruns")
lat = loop["pv_to_op_ns"]
print(f"PV frame received -> OP frame sent: p50 {lat['p50'] / 1e6:.2f} ms, "
      f"p99 {lat['p99'] / 1e6:.2f} ms (peers send at any phase of the 100 ms scan)")
c.done()
