#!/usr/bin/python3
"""The CANopen heartbeat of the real stictiond on vcan, at real time (0.1 s
scans), watched with candump:

  1. heartbeat node 1 every 0.5 s: COB-ID 0x701, one byte 0x05 (operational),
     at its period (the intervals are printed);
  2. the scan thread stalled for 2 s (test hook: STICTIOND_TEST_HOOKS=1 and
     SIGUSR1): none later than one period (and a scan) after the stall began,
     until the scan runs again, then at its period again;
  3. the whole process stopped with SIGSTOP for 2 s (what a debugger or a
     frozen box does): none after it until SIGCONT, then at its period again;
  4. stictiond killed with SIGKILL: none after it.
No plant is on the bus: the loop is in FAILSAFE (stale PV), which is still a
live controller writing its fail-safe OP, so the heartbeat goes on.
Exit 77 (skipped) without vcan.
"""
import os
import signal
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vcan_lib as v  # noqa: E402

a = v.args()
v.require_vcan(("candump",))

HB, SCAN, STALL, SLACK = 0.5, 0.1, 2.0, 0.05
wd = v.workdir()
cfg = v.config_for(a.config, wd)
c = v.Checks("heartbeat")
dump = v.Candump(wd, [0x701, 0x201], "hb")
env = dict(os.environ, STICTIOND_TEST_HOOKS="1", STICTIOND_TEST_STALL_MS=str(int(STALL * 1000)))
log = open(os.path.join(wd, "stictiond.log"), "w")
daemon = subprocess.Popen(
    [a.stictiond, "--config", cfg, "--socket", os.path.join(wd, "ctl.sock"),
     "--set", "loop.fv101.can.heartbeat_node=1", "--set", f"loop.fv101.can.heartbeat_period={HB}",
     "--set", "daemon.retain_interval=0"],
    stdout=log, stderr=subprocess.STDOUT, env=env)
time.sleep(6.0)
t_stall = time.time()
daemon.send_signal(signal.SIGUSR1)
time.sleep(STALL + 2.5)
t_stop = time.time()
daemon.send_signal(signal.SIGSTOP)
time.sleep(STALL)
t_cont = time.time()
daemon.send_signal(signal.SIGCONT)
time.sleep(2.5)
t_kill = time.time()
daemon.send_signal(signal.SIGKILL)
rc = daemon.wait(timeout=10)
time.sleep(3 * HB)
dump.stop()
print(open(os.path.join(wd, "stictiond.log")).read(), end="")
c.check(rc == -signal.SIGKILL, f"stictiond killed by SIGKILL (returncode {rc})")

frames = dump.frames()
hb = [(t, d) for t, i, d in frames if i == 0x701]
op = [t for t, i, d in frames if i == 0x201]
c.check(len(hb) > 10, f"{len(hb)} heartbeat frames on 0x701")
c.check(all(d == b"\x05" for _, d in hb), "every heartbeat is one byte, 0x05 (operational)")
times = [t for t, _ in hb]


def intervals(ts):
    return [b - a_ for a_, b in zip(ts, ts[1:])]


# 1. the period, before the stall
steady = intervals([t for t in times if t < t_stall])
if steady:
    mean, sd = statistics.mean(steady), statistics.pstdev(steady)
    print(f"heartbeat intervals before the stall: n {len(steady)}, mean {mean * 1e3:.2f} ms, "
          f"sd {sd * 1e3:.2f} ms, min {min(steady) * 1e3:.2f} ms, max {max(steady) * 1e3:.2f} ms "
          f"(period {HB * 1e3:.0f} ms, scans {SCAN * 1e3:.0f} ms)")
    c.check(len(steady) >= 8, f"{len(steady)} intervals measured")
    c.check(abs(mean - HB) < 0.01, f"mean interval {mean * 1e3:.2f} ms = {HB * 1e3:.0f} ms")
    c.check(min(steady) > HB - SCAN / 2 and max(steady) < HB + SCAN / 2,
            f"every interval within half a scan of the period ({min(steady) * 1e3:.1f} .. "
            f"{max(steady) * 1e3:.1f} ms)")
else:
    c.check(False, "no heartbeat before the stall")

# 2. the stall: the scan polls the hook once per scan, so it stops within a
# scan; a heartbeat already due may still go in that scan.
during = [t for t in times if t_stall + HB + SCAN + SLACK < t < t_stall + STALL]
c.check(not during, f"no heartbeat from {(HB + SCAN) * 1e3:.0f} ms after the stall began until it "
        f"ended ({len(during)} seen)")
gap = next(((a_, b) for a_, b in zip(times, times[1:]) if a_ >= t_stall - HB and b - a_ > 1.5 * HB),
           None)
if gap:
    print(f"stall: heartbeat gap {(gap[1] - gap[0]) * 1e3:.0f} ms (last one {(gap[0] - t_stall) * 1e3:+.0f} ms "
          f"from SIGUSR1, next {(gap[1] - t_stall) * 1e3:+.0f} ms)")
    c.check(STALL - SCAN - SLACK < gap[1] - gap[0] < STALL + HB + SCAN + SLACK,
            f"the stall shows as a {(gap[1] - gap[0]) * 1e3:.0f} ms gap (stall {STALL * 1e3:.0f} ms)")
else:
    c.check(False, "no gap in the heartbeats around the stall")
after_stall = intervals([t for t in times if t_stall + STALL + HB < t < t_stop])


# After a stall or SIGCONT the scan timer skips the missed scans; on a loaded
# box the first scans after it may still run a scan late, so these intervals
# are judged within a scan (and the slack), the steady ones above within half.
def near_period(xs):
    return len(xs) >= 2 and all(HB - SCAN - SLACK < x < HB + SCAN + SLACK for x in xs)


c.check(near_period(after_stall),
        f"at its period again after the stall ({len(after_stall)} intervals: "
        f"{', '.join(f'{x * 1e3:.0f}' for x in after_stall)} ms)")

# 3. SIGSTOP: the process stops at once (a frame already queued may still go).
stopped = [t for t in times if t_stop + SLACK < t < t_cont]
last_before = max((t for t in times if t <= t_stop + SLACK), default=None)
first_after = min((t for t in times if t >= t_cont), default=None)
c.check(not stopped, f"no heartbeat while stopped by SIGSTOP ({len(stopped)} seen in "
        f"{(t_cont - t_stop) * 1e3:.0f} ms)")
if last_before is not None and first_after is not None:
    print(f"SIGSTOP: last heartbeat {(last_before - t_stop) * 1e3:+.0f} ms from SIGSTOP, first "
          f"{(first_after - t_cont) * 1e3:+.0f} ms from SIGCONT: gap "
          f"{(first_after - last_before) * 1e3:.0f} ms")
    c.check(t_stop - last_before < HB + SCAN,
            f"alive until SIGSTOP (last heartbeat {(t_stop - last_before) * 1e3:.0f} ms before)")
    c.check(first_after - t_cont < SCAN + SLACK,
            f"back within a scan of SIGCONT ({(first_after - t_cont) * 1e3:.0f} ms)")
else:
    c.check(False, "heartbeats around SIGSTOP/SIGCONT")
after_cont = intervals([t for t in times if t_cont + HB < t < t_kill])
c.check(near_period(after_cont),
        f"at its period again after SIGCONT ({len(after_cont)} intervals: "
        f"{', '.join(f'{x * 1e3:.0f}' for x in after_cont)} ms)")

# 4. SIGKILL
last = max((t for t in times if t <= t_kill + SLACK), default=None)
late = [t for t in times if t > t_kill + SLACK]
c.check(last is not None and t_kill - last < HB + SCAN,
        f"alive until the kill (last heartbeat {(t_kill - last) * 1e3:.0f} ms before it)" if last
        else "no heartbeat before the kill")
c.check(not late, f"no heartbeat after SIGKILL ({len(late)} seen in {3 * HB:.1f} s)")
c.check(not [t for t in op if t > t_kill + SLACK], "no OP frame after SIGKILL either")
c.done()
