"""Helpers of the vcan script tests: interface checks, processes, candump logs."""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SKIP = 77  # ctest SKIP_RETURN_CODE


def iface():
    return os.environ.get("VCAN_IFACE") or "vcan0"


def require_vcan(tools=("candump", "cansend", "cangen")):
    """Exit 77 (skipped) with a reason when the bus or a tool is missing."""
    import socket
    try:
        s = socket.socket(socket.PF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        s.bind((iface(),))
        s.close()
    except OSError as e:
        print(f"SKIPPED: no usable {iface()} ({e}): run under tools/vcan-run", flush=True)
        sys.exit(SKIP)
    for t in tools:
        if shutil.which(t) is None:
            print(f"SKIPPED: {t} not found (apt-get install can-utils)", flush=True)
            sys.exit(SKIP)


def config_for(path, workdir):
    """The config with its interface set to this run's vcan and, unless it names
    one, a state_dir of this run's own (never the installed daemon's
    /var/lib/stictiond); nothing else changed."""
    text = open(path).read()
    text = re.sub(r"^interface = \S+", f"interface = {iface()}", text, flags=re.M)
    if not re.search(r"^state_dir\s*=", text, flags=re.M):
        state = os.path.join(workdir, "state")
        os.makedirs(state, exist_ok=True)
        line = f"state_dir = {state}\n"
        text, found = re.subn(r"^\[daemon\][ \t]*\n", lambda m: m.group(0) + line, text,
                              count=1, flags=re.M)
        if not found:
            text = "[daemon]\n" + line + text
    out = os.path.join(workdir, os.path.basename(path))
    with open(out, "w") as f:
        f.write(text)
    return out


class Candump:
    """candump -L in the background; frames() -> [(t, id, bytes)]."""

    def __init__(self, workdir, filters, name="candump"):
        self.path = os.path.join(workdir, name + ".log")
        spec = iface() + "," + ",".join(f"{i:X}:7FF" for i in filters)
        self.proc = subprocess.Popen(["candump", "-L", spec], stdout=open(self.path, "w"),
                                     stderr=subprocess.PIPE)
        time.sleep(0.3)

    def stop(self):
        self.proc.send_signal(signal.SIGINT)
        self.proc.wait(timeout=10)

    def frames(self):
        out = []
        for line in open(self.path):
            m = re.match(r"\((\d+\.\d+)\) \S+ ([0-9A-F]+)#([0-9A-F]*)", line.strip())
            if m:
                out.append((float(m.group(1)), int(m.group(2), 16), bytes.fromhex(m.group(3))))
        return out


def u16(b, i):
    return b[i] | (b[i + 1] << 8)


def s16(b, i):
    v = u16(b, i)
    return v - 65536 if v >= 32768 else v


def start_daemon(stictiond, config, workdir, duration):
    status = os.path.join(workdir, "status.json")
    log = open(os.path.join(workdir, "stictiond.log"), "w")
    p = subprocess.Popen([stictiond, "--config", config, "--socket", os.path.join(workdir, "ctl.sock"),
                          "--duration", str(duration), "--status-json", status],
                         stdout=log, stderr=subprocess.STDOUT)
    return p, status


def finish_daemon(p, status, workdir, timeout):
    rc = p.wait(timeout=timeout)
    print(open(os.path.join(workdir, "stictiond.log")).read(), end="")
    if rc != 0:
        raise SystemExit(f"FAIL: stictiond exited {rc}")
    return json.load(open(status))


class Checks:
    def __init__(self, name):
        self.name, self.failed, self.passed = name, 0, 0

    def check(self, ok, what):
        print(("ok: " if ok else "FAIL: ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1

    def done(self):
        print(f"{self.name}: {self.passed} passed, {self.failed} failed", flush=True)
        sys.exit(1 if self.failed else 0)


def workdir():
    return tempfile.mkdtemp(prefix="stiction-vcan-")


def args():
    """The command line both daemon-level vcan scripts take."""
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("--stictiond", required=True)
    ap.add_argument("--plant", required=True)
    ap.add_argument("--config", required=True)
    return ap.parse_args()
