#!/usr/bin/env python3
"""The delay line of tools/netns/sw-netns (tools/netns/delay-line; docs/multi-host.md, "Added
latency"): `delay_line_test.py CHECK`, one ctest per CHECK, each in a lab of its own named after
its PID (removed at the end, also on failure). SW_NETNS_DELAY=line makes sw-netns use the delay
line even where the kernel has sch_netem, so these test the line wherever they run.

Link b is shaped to 1gbit with DELAY_MS each way. Oracles are lower bounds the line guarantees
(it holds every packet at least DELAY_MS after the kernel queued it, in each direction), not
speeds: a round trip b -> a -> b crosses the line twice, so it takes at least 2 x DELAY_MS
whatever the load on the machine; without the line (a veth, microseconds) it is far below.

  ping      ping's smallest round trip from b to the display's address is >= 2 x DELAY_MS
  tcp       a TCP connection from b to a, as `ss -tin` on b reports it: its smallest RTT sample
            (minrtt) is >= 2 x DELAY_MS, so the sender's own TCP sees the long path (a relay
            that terminates TCP would show microseconds here)
  link      `sw-netns link LAB b down` cuts the delayed link (no echo comes back) and `up`
            restores it through the line (replies again, still >= 2 x DELAY_MS)
  down      `sw-netns down` leaves no namespace and no delay-line process of the lab; and a
            delay line whose lab vanished without sw-netns (ip netns del) ends by itself

Exits 77 (skipped, with a line saying why) without root, ip netns or /dev/net/tun. Every
command runs with a timeout.
"""
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SW_NETNS = os.path.join(HERE, "../../tools/netns/sw-netns")
DISPLAY = "10.77.0.1"
HOST_B = "10.77.1.2"
DELAY_MS = 5
ENV = dict(os.environ, SW_NETNS_DELAY="line")


class Failed(Exception):
    pass


def run(args, timeout=30, check=True):
    r = subprocess.run(args, capture_output=True, text=True, timeout=timeout, env=ENV)
    if check and r.returncode != 0:
        raise Failed(f"{' '.join(args)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    return r


def netns(*args, check=True):
    return run([SW_NETNS, *args], check=check)


def ping_min_ms(lab, host, address, count=5):
    """ping's smallest round trip in ms, or None if no echo came back."""
    r = run([SW_NETNS, "exec", lab, host, "ping", "-n", "-q", "-c", str(count), "-i", "0.2",
             "-W", "1", address], timeout=5 + count, check=False)
    m = re.search(r"= ([0-9.]+)/", r.stdout)
    return float(m.group(1)) if m else None


def delay_line_pids(lab):
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                args = f.read().split(b"\0")
        except OSError:
            continue
        if len(args) > 2 and args[1].endswith(b"/delay-line") and args[2] == lab.encode():
            found.append(int(pid))
    return found


def check_ping(lab):
    rtt = ping_min_ms(lab, "b", DISPLAY)
    if rtt is None or rtt < 2 * DELAY_MS:
        raise Failed(f"ping b -> a: smallest round trip {rtt} ms, expected >= {2 * DELAY_MS}")
    print(f"ping b -> a: smallest round trip {rtt:.3f} ms (>= {2 * DELAY_MS})")


# The sender (on b) sends 4 MiB, then reads its own connection's `ss -tin` line before closing.
SINK = """
import socket, sys
s = socket.create_server((sys.argv[1], 0)); s.settimeout(20)
print(s.getsockname()[1], flush=True)
c, _ = s.accept(); c.settimeout(20)
while c.recv(1 << 20): pass
"""
SENDER = """
import socket, subprocess, sys
c = socket.create_connection((sys.argv[1], int(sys.argv[2])), timeout=20)
c.sendall(b"x" * (4 << 20))
port = c.getsockname()[1]
print(subprocess.run(["ss", "-tin", "sport", "=", f":{port}"], capture_output=True, text=True,
                     timeout=10).stdout, flush=True)
"""


def check_tcp(lab):
    sink = subprocess.Popen([SW_NETNS, "exec", lab, "a", "timeout", "30", sys.executable, "-c",
                             SINK, DISPLAY], stdout=subprocess.PIPE, text=True, env=ENV)
    try:
        port = sink.stdout.readline().strip()
        if not port.isdigit():
            raise Failed("the TCP sink on a did not start")
        r = run([SW_NETNS, "exec", lab, "b", "timeout", "30", sys.executable, "-c", SENDER,
                 DISPLAY, port])
        sink.wait(timeout=30)
    finally:
        if sink.poll() is None:
            sink.kill()
            sink.wait()
    m = re.search(r"minrtt:([0-9.]+)", r.stdout)
    if not m or float(m.group(1)) < 2 * DELAY_MS:
        raise Failed(f"TCP b -> a: minrtt {m and m.group(1)} ms, expected >= {2 * DELAY_MS}:\n"
                     + r.stdout)
    print(f"TCP b -> a, ss -tin on b: minrtt {m.group(1)} ms (>= {2 * DELAY_MS}), "
          f"rtt {re.search(r' rtt:([0-9./]+)', r.stdout).group(1)}")


def check_link(lab):
    netns("link", lab, "b", "down")
    rtt = ping_min_ms(lab, "b", DISPLAY, count=3)
    if rtt is not None:
        raise Failed(f"link b is down, yet ping b -> a came back ({rtt} ms)")
    netns("link", lab, "b", "up")
    rtt = ping_min_ms(lab, "b", DISPLAY)
    if rtt is None or rtt < 2 * DELAY_MS:
        raise Failed(f"link b back up: ping b -> a {rtt} ms, expected >= {2 * DELAY_MS}")
    print(f"link b down: no echo; up again: smallest round trip {rtt:.3f} ms")


def wait_gone(lab, seconds):
    end = time.monotonic() + seconds
    while delay_line_pids(lab) and time.monotonic() < end:
        time.sleep(0.05)
    return not delay_line_pids(lab)


def check_down(lab):
    if not delay_line_pids(lab):
        raise Failed("no delay-line process after sw-netns shape")
    netns("down", lab)
    left = [n for n in os.listdir("/run/netns") if n.startswith(lab + "-")]
    if left or delay_line_pids(lab):
        raise Failed(f"after sw-netns down: namespaces {left}, processes {delay_line_pids(lab)}")
    netns("up", lab)
    netns("shape", lab, "b", "1gbit", f"{DELAY_MS}ms")
    for h in "abc":
        run(["ip", "netns", "del", f"{lab}-{h}"], timeout=10)
    # It looks twice a second; 3 s leaves room for a loaded machine.
    if not wait_gone(lab, 3):
        raise Failed("the delay line outlived its lab's namespaces by 3 s")
    print("sw-netns down: nothing left; ip netns del: the delay line ended by itself")


def main():
    checks = {"ping": check_ping, "tcp": check_tcp, "link": check_link, "down": check_down}
    if len(sys.argv) != 2 or sys.argv[1] not in checks:
        print(f"usage: delay_line_test.py {'|'.join(checks)}", file=sys.stderr)
        return 2
    if not os.path.exists("/dev/net/tun"):
        print("SKIP: no /dev/net/tun (the delay line's TUN devices)")
        return 77
    lab = f"dl{os.getpid()}"
    up = netns("up", lab, check=False)
    if up.returncode != 0:
        print("SKIP: network namespaces are not available here (ip netns add needs root: "
              f"CAP_NET_ADMIN and CAP_SYS_ADMIN): {(up.stderr.strip().splitlines() or [''])[-1]}")
        return 77
    try:
        shaped = netns("shape", lab, "b", "1gbit", f"{DELAY_MS}ms", check=False)
        if shaped.returncode != 0 and "TUN device" in shaped.stderr:
            print(f"SKIP: TUN devices cannot be made here: {shaped.stderr.strip()}")
            return 77
        if shaped.returncode != 0:
            raise Failed(f"sw-netns shape failed:\n{shaped.stderr}")
        checks[sys.argv[1]](lab)
    except (Failed, subprocess.TimeoutExpired) as e:
        print(f"FAILED: {e}")
        return 1
    finally:
        netns("down", lab, check=False)
    return 0


if __name__ == "__main__":
    sys.exit(main())
