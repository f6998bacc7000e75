#!/usr/bin/env python3
"""link-bench: which intermediate-image codec wins at which link speed, with and without
pipelining, over links between network namespaces (docs/multi-host.md).

A benchmark, not a test: it checks nothing against a threshold. It makes a lab of
tools/netns/sw-netns (removed at the end, also on failure or Ctrl-C), and for every link, codec,
pixel format and pipeline depth runs sw-compositor-bench --listen on host a (the display side:
requests, receives, decodes and warps the paper's rotation) with one sw-compositor rank started
on host b through mpirun and tools/netns/netns-rsh. Link b is shaped with a token bucket
(sw-netns shape); every link but the bare veth (and 1g-veth, the bucket alone: what the line
itself costs) goes through sw-netns's delay line (SW_NETNS_DELAY=line,
tools/netns/delay-line), with 0 or 5 ms added each way: the same path
with and without the latency, which the end-to-end TCP connection sees (its RTT, window growth
and ACK clock), as over a long link. The user-space relay that added latency before is gone:
it terminated TCP, so the connection never saw the long path.

Prints one markdown table per link (median reply bytes, one frame's round trip at depth 1,
frames per second at each depth) and writes every sw-compositor-bench result to --json.
Needs root (ip netns) and a build (default build/ci).

  sudo tools/netns/link-bench.py [--build build/ci] [--frames 20] [--size 512] [--json F]
                                 [--links veth,1g,1g+5,100m,100m+5,1g-veth]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SW_NETNS = os.path.join(HERE, "sw-netns")
RSH = os.path.join(HERE, "netns-rsh")
DISPLAY = "10.77.0.1"
HOST_B = "10.77.1.2"

LINKS = {  # key: (name, tbf rate or None for the bare veth, added latency each way in ms,
    #             through the delay line); the default is all but the last
    "veth": ("veth", None, 0, False),
    "1g": ("1 Gbit/s, delay line + 0 ms", "1gbit", 0, True),
    "1g+5": ("1 Gbit/s, delay line + 5 ms", "1gbit", 5, True),
    "100m": ("100 Mbit/s, delay line + 0 ms", "100mbit", 0, True),
    "100m+5": ("100 Mbit/s, delay line + 5 ms", "100mbit", 5, True),
    "1g-veth": ("1 Gbit/s, veth (no delay line)", "1gbit", 0, False),
}
VARIANTS = [("raw", "float32"), ("rle-window", "float32"), ("lz4-window", "float32"),
            ("zstd-window", "float32"), ("rle-window", "float16"), ("lz4-window", "float16"),
            ("zstd-window", "float16")]
DEPTHS = [1, 2]


def netns(*args, check=True, line=False):
    return subprocess.run([SW_NETNS, *args], check=check, timeout=60, capture_output=True,
                          text=True, env=dict(os.environ, SW_NETNS_DELAY="line" if line else ""))


def one_run(lab, build, folder, link, codec, fmt, depth, frames, size):
    bench = os.path.join(build, "tools/sw-compositor-bench/sw-compositor-bench")
    out_json = os.path.join(folder, f"{codec}-{fmt}-{depth}.json")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    display = subprocess.Popen(
        [SW_NETNS, "exec", lab, "a", bench, "--listen", "0", "--listen-address", DISPLAY,
         "--volume", "synthetic:engine", "--frames", str(frames), "--size", str(size),
         "--partition", "equal", "--codec", codec, "--format", fmt, "--pipeline", str(depth),
         "--json", out_json], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        env=env)
    head = ""
    while "--connect HOST:" not in head:
        line = display.stdout.readline()
        if not line:
            raise RuntimeError("sw-compositor-bench ended early:\n" + head)
        head += line
    port = int(re.search(r"waiting on port (\d+)", head).group(1))
    token = re.search(r"SW_SESSION_TOKEN_FILE=(\S+)", head).group(1)
    session = tempfile.mkdtemp(prefix="ompi-", dir=folder)
    group_env = dict(env, SW_SESSION_TOKEN_FILE=token, SW_NETNS_LAB=lab,
                     OMPI_MCA_orte_tmpdir_base=session,
                     PATH=os.path.join(build, "tools/sw-compositor") + ":" + env["PATH"])
    group = subprocess.Popen(
        [SW_NETNS, "exec", lab, "a", "mpirun", "--host", HOST_B, "-np", "1", "--mca",
         "plm_rsh_agent", RSH, "--mca", "oob_tcp_if_include", "10.77.0.0/16", "--mca",
         "btl_tcp_if_include", "10.77.0.0/16", "-x", "SW_SESSION_TOKEN_FILE", "sw-compositor",
         "--connect", f"{DISPLAY}:{port}"], stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL, env=group_env)
    try:
        rest, _ = display.communicate(timeout=600)
        if display.returncode != 0:
            raise RuntimeError(f"sw-compositor-bench failed ({display.returncode}):\n{head}{rest}")
        group.wait(timeout=60)
    finally:
        for p in (display, group):
            if p and p.poll() is None:
                p.kill()
                p.wait()
    with open(out_json) as f:
        return json.load(f)["results"][0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=os.path.join(HERE, "../../build/ci"))
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--json", default="")
    parser.add_argument("--links", default=",".join(list(LINKS)[:-1]),
                        help="which links, of " + ", ".join(LINKS))
    args = parser.parse_args()
    unknown = [k for k in args.links.split(",") if k not in LINKS]
    if unknown:
        parser.error(f"--links: unknown {', '.join(unknown)} (known: {', '.join(LINKS)})")
    lab = f"swbench{os.getpid()}"
    folder = tempfile.mkdtemp(prefix="link-bench-")
    netns("up", lab)
    results = []
    try:
        for link in (LINKS[k] for k in args.links.split(",")):
            if link[1]:
                netns("shape", lab, "b", link[1], f"{link[2]}ms", line=link[3])
            rows = []
            for codec, fmt in VARIANTS:
                row = {"link": link[0], "codec": codec, "format": fmt}
                for depth in DEPTHS:
                    r = one_run(lab, args.build, folder, link, codec, fmt, depth, args.frames,
                                args.size)
                    row[f"depth{depth}"] = r
                    print(f"  {link[0]} {codec} {fmt} depth {depth}: {r['rotation_fps']:.1f}"
                          f" frames/s", file=sys.stderr, flush=True)
                rows.append(row)
            results += rows
            print(f"\n{link[0]}:\n")
            print("| codec | pixels | reply MB | frame ms (depth 1) | frames/s depth 1 |"
                  " frames/s depth 2 |")
            print("|---|---|---|---|---|---|")
            best = max(rows, key=lambda x: max(x["depth1"]["rotation_fps"],
                                               x["depth2"]["rotation_fps"]))
            for row in rows:
                mark = "**" if row is best else ""
                one, two = row["depth1"], row["depth2"]
                print(f"| {mark}{row['codec']}{mark} | {row['format']} |"
                      f" {one['reply_bytes'] / 1e6:.2f} | {one['frame_ms']:.1f} |"
                      f" {one['rotation_fps']:.1f} | {two['rotation_fps']:.1f} |", flush=True)
    finally:
        netns("down", lab, check=False)
        shutil.rmtree(folder, ignore_errors=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"frames": args.frames, "size": args.size, "results": results}, f,
                      indent=1)


if __name__ == "__main__":
    main()
