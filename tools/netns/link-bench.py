#!/usr/bin/env python3
"""link-bench: which intermediate-image codec wins at which link speed, with and without
pipelining, over links between network namespaces (docs/multi-host.md).

A benchmark, not a test: it checks nothing against a threshold. It makes a lab of
tools/netns/sw-netns (removed at the end, also on failure or Ctrl-C), and for every link, codec,
pixel format and pipeline depth runs sw-compositor-bench --listen on host a (the display side:
requests, receives, decodes and warps the paper's rotation) with one sw-compositor rank started
on host b through mpirun and tools/netns/netns-rsh. Link b is shaped with a token bucket
(sw-netns shape); "added latency" is a user-space relay on host a that holds every chunk for
the given time in each direction before passing it on, since sch_netem (tc's delay) is missing
from some kernels, this machine's among them. The relay adds the latency to every request and
reply as netem would, but acknowledges at once, so TCP's window sees a short path: it models
round trips, not a long fat pipe.

Prints one markdown table per link (median reply bytes, one frame's round trip at depth 1,
frames per second at each depth) and writes every sw-compositor-bench result to --json.
Needs root (ip netns) and a build (default build/ci).

  sudo tools/netns/link-bench.py [--build build/ci] [--frames 20] [--size 512] [--json F]
"""
import argparse
import asyncio
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SW_NETNS = os.path.join(HERE, "sw-netns")
RSH = os.path.join(HERE, "netns-rsh")
DISPLAY = "10.77.0.1"
HOST_B = "10.77.1.2"

LINKS = [  # (name, tbf rate or None for the bare veth, added latency each way in ms)
    ("veth", None, 0),
    ("1 Gbit/s", "1gbit", 0),
    ("100 Mbit/s", "100mbit", 0),
    ("100 Mbit/s + 5 ms", "100mbit", 5),
]
VARIANTS = [("raw", "float32"), ("rle-window", "float32"), ("lz4-window", "float32"),
            ("zstd-window", "float32"), ("rle-window", "float16"), ("lz4-window", "float16"),
            ("zstd-window", "float16")]
DEPTHS = [1, 2]


def netns(*args, check=True):
    return subprocess.run([SW_NETNS, *args], check=check, timeout=60, capture_output=True,
                          text=True)


def relay_main(target_port, delay_ms):
    """Forwards a new port of DISPLAY (printed on stdout) to DISPLAY:target_port, each chunk
    held delay_ms, in order, both ways. Runs on host a (`link-bench.py --relay`)."""
    delay_s = delay_ms / 1000.0

    async def carry(reader, writer, loop):
        queue = asyncio.Queue()

        async def pump():
            while True:
                stamp, data = await queue.get()
                wait = stamp + delay_s - loop.time()
                if wait > 0:
                    await asyncio.sleep(wait)
                if not data:
                    writer.close()
                    return
                writer.write(data)
                await writer.drain()

        task = asyncio.create_task(pump())
        while True:
            data = await reader.read(1 << 16)
            queue.put_nowait((loop.time(), data))
            if not data:
                break
        await task

    async def serve():
        loop = asyncio.get_running_loop()

        async def connection(reader, writer):
            up_reader, up_writer = await asyncio.open_connection(DISPLAY, target_port)
            await asyncio.gather(carry(reader, up_writer, loop), carry(up_reader, writer, loop),
                                 return_exceptions=True)

        server = await asyncio.start_server(connection, DISPLAY, 0)
        print(server.sockets[0].getsockname()[1], flush=True)
        async with server:
            await server.serve_forever()

    asyncio.run(serve())


def start_relay(lab, target_port, delay_ms):
    """The relay as its own process on host a, and its port."""
    proc = subprocess.Popen([SW_NETNS, "exec", lab, "a", sys.executable, __file__, "--relay",
                             str(target_port), str(delay_ms)], stdout=subprocess.PIPE, text=True)
    return proc, int(proc.stdout.readline())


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
    relay = None
    if link[2] > 0:
        relay, port = start_relay(lab, port, link[2])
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
        for p in (display, group, relay):
            if p and p.poll() is None:
                p.kill()
                p.wait()
    with open(out_json) as f:
        return json.load(f)["results"][0]


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--relay":
        relay_main(int(sys.argv[2]), float(sys.argv[3]))
        return
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=os.path.join(HERE, "../../build/ci"))
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--json", default="")
    args = parser.parse_args()
    lab = f"swbench{os.getpid()}"
    folder = tempfile.mkdtemp(prefix="link-bench-")
    netns("up", lab)
    results = []
    try:
        for link in LINKS:
            if link[1]:
                netns("shape", lab, "b", link[1])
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
