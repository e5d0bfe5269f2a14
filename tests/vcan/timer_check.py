#!/usr/bin/python3
"""Check that periodic 100 ms timers keep time (e.g. inside the UML guest).

    tools/vcan-run -- tests/vcan/timer_check.py [--periods 50] [--max-dev-ms 20]

Runs PERIODS periods of 100 ms with timerfd (periodic, CLOCK_MONOTONIC) and
with clock_nanosleep(TIMER_ABSTIME), and prints for each the largest deviation
of a wake-up from its ideal time, the shortest and longest period and the
drift of the whole run. It also compares CLOCK_MONOTONIC against
CLOCK_REALTIME over the run. Exits 1 if a deviation exceeds --max-dev-ms (a
sanity bound, not a latency figure: the UML guest is not real-time).
"""
import argparse
import ctypes
import ctypes.util
import os
import struct
import sys
import time

CLOCK_MONOTONIC = 1
TIMER_ABSTIME = 1
PERIOD_NS = 100_000_000


class Timespec(ctypes.Structure):
    _fields_ = [("tv_sec", ctypes.c_long), ("tv_nsec", ctypes.c_long)]


class Itimerspec(ctypes.Structure):
    _fields_ = [("it_interval", Timespec), ("it_value", Timespec)]


libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
libc.timerfd_create.argtypes = [ctypes.c_int, ctypes.c_int]
libc.timerfd_settime.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.POINTER(Itimerspec), ctypes.c_void_p]
libc.clock_nanosleep.argtypes = [ctypes.c_int, ctypes.c_int, ctypes.POINTER(Timespec), ctypes.c_void_p]


def summarize(name, t0, wakes):
    devs = [abs(t - (t0 + (i + 1) * PERIOD_NS)) / 1e6 for i, t in enumerate(wakes)]
    periods = [(b - a) / 1e6 for a, b in zip([t0] + wakes[:-1], wakes)]
    drift = (wakes[-1] - t0 - len(wakes) * PERIOD_NS) / 1e6
    print(f"{name:16s} {len(wakes)} x 100 ms: max deviation {max(devs):7.3f} ms, "
          f"period min {min(periods):8.3f} max {max(periods):8.3f} ms, end drift {drift:+.3f} ms")
    return max(devs)


def run_timerfd(n):
    fd = libc.timerfd_create(CLOCK_MONOTONIC, 0)
    if fd < 0:
        raise OSError(ctypes.get_errno(), "timerfd_create")
    spec = Itimerspec(Timespec(0, PERIOD_NS), Timespec(0, PERIOD_NS))
    t0 = time.monotonic_ns()
    if libc.timerfd_settime(fd, 0, ctypes.byref(spec), None) != 0:
        raise OSError(ctypes.get_errno(), "timerfd_settime")
    wakes, overruns = [], 0
    try:
        while len(wakes) < n:
            (expirations,) = struct.unpack("Q", os.read(fd, 8))
            overruns += expirations - 1
            wakes.append(time.monotonic_ns())
    finally:
        os.close(fd)
    if overruns:
        print(f"timerfd: {overruns} overrun(s)")
    return summarize("timerfd", t0, wakes)


def run_nanosleep(n):
    t0 = time.monotonic_ns()
    wakes = []
    for i in range(1, n + 1):
        target = t0 + i * PERIOD_NS
        ts = Timespec(target // 1_000_000_000, target % 1_000_000_000)
        while True:
            rc = libc.clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, ctypes.byref(ts), None)
            if rc == 0:
                break
            if rc != 4:  # EINTR: retry
                raise OSError(rc, "clock_nanosleep")
        wakes.append(time.monotonic_ns())
    return summarize("clock_nanosleep", t0, wakes)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--periods", type=int, default=50)
    ap.add_argument("--max-dev-ms", type=float, default=20.0)
    args = ap.parse_args()
    m0, r0 = time.monotonic_ns(), time.time_ns()
    worst = max(run_timerfd(args.periods), run_nanosleep(args.periods))
    m1, r1 = time.monotonic_ns(), time.time_ns()
    print(f"CLOCK_REALTIME vs CLOCK_MONOTONIC over {(m1 - m0) / 1e9:.1f} s: "
          f"{((r1 - r0) - (m1 - m0)) / 1e6:+.3f} ms")
    if worst > args.max_dev_ms:
        print(f"FAIL: deviation {worst:.3f} ms > {args.max_dev_ms} ms", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
