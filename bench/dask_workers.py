#!/usr/bin/python3
"""lenswave.distributed.build with 1 and with 2 Dask workers (--nthreads 1
each, a scheduler on 127.0.0.1), the same plan, against the one-machine
`lenswave build --threads 1` of the same input: wall time of each, the
speedup of 2 workers over 1 (target >= 1.7 on a 2-core machine), and whether
each store is byte-identical (SHA-256) to the one-machine build. Also what
does not depend on the machine's load: each task's CPU time (the command's
rusage), their sum and largest, and the critical path (per stage its
costliest task, then the merge), with the makespan two workers would have
if every task took its CPU time (each stage's tasks longest first to the
first free worker, the next stage after the whole stage) and the speedup
that gives.

    PYTHONPATH=build/python bench/dask_workers.py [--side 32768] [--tasks 8] [--work /tmp/lenswave_dask] [--rounds 3 --reuse-build]
    PYTHONPATH=build/python bench/dask_workers.py --input V.raw --raw 8192x8192x8:uint8

The default input is a SIDE x SIDE 8-bit TIFF (build/bench/make_big_image,
1 GiB at 32768; ~4 GiB of disk in --work). Figures: one run, ratios; the
machine is shared.
"""
import argparse
import hashlib
import json
import os
import pathlib
import shutil
import socket
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[1]


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def with_workers(n, work, fn):
    """Runs fn(client) on a fresh scheduler with n single-threaded workers."""
    from distributed import Client
    port = free_port()
    logs = open(work / f"dask_{n}.log", "w")
    procs = [subprocess.Popen(["dask", "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              stdout=logs, stderr=subprocess.STDOUT)]
    procs += [subprocess.Popen(["dask", "worker", f"tcp://127.0.0.1:{port}", "--nthreads", "1", "--nworkers", "1",
                                "--no-dashboard", "--local-directory", str(work / f"worker{k}")],
                               stdout=logs, stderr=subprocess.STDOUT) for k in range(n)]
    try:
        with Client(f"tcp://127.0.0.1:{port}", timeout=60) as client:
            client.wait_for_workers(n, timeout=120)
            return fn(client)
    finally:
        for p in procs:
            p.kill()
            p.wait()


def makespan(stages, workers):
    """Wall time of `stages` (lists of task seconds, one stage after the
    other) on `workers` workers, longest task first to the first free one."""
    total = 0.0
    for costs in stages:
        free = [0.0] * workers
        for c in sorted(costs, reverse=True):
            free[free.index(min(free))] += c
        total += max(free)
    return total


def cpu_figures(timings):
    by_stage = {}
    for t in timings:
        by_stage.setdefault(t["stage"], []).append(t["cpu_s"])
    stages = [by_stage[s] for s in sorted(by_stage)]
    cpu = [t["cpu_s"] for t in timings]
    one, two = makespan(stages, 1), makespan(stages, 2)
    # What the run did: each stage's span on the wall clock, the gap to the
    # next stage (the scheduler's round trip and the process start), and
    # how long the first worker to finish a stage waited for the last.
    t0 = min(t["start"] for t in timings)
    spans, idle = [], []
    for s in sorted(by_stage):
        ts = [t for t in timings if t["stage"] == s]
        ends = {}
        for t in ts:
            ends[t["worker"]] = max(ends.get(t["worker"], 0), t["start"] + t["wall_s"])
        spans.append([round(min(t["start"] for t in ts) - t0, 2), round(max(ends.values()) - t0, 2)])
        idle.append(round(max(ends.values()) - min(ends.values()), 2) if len(ends) > 1 else 0)
    gaps = [round(b[0] - a[1], 3) for a, b in zip(spans, spans[1:])]
    return {"stage_spans_s": spans, "stage_gaps_s": gaps, "worker_idle_at_stage_end_s": idle,
            "workers": len({t["worker"] for t in timings}),"cpu_s": [round(t["cpu_s"], 2) for t in timings], "wall_s": [round(t["wall_s"], 2) for t in timings],
            "cpu_sum_s": round(sum(cpu), 2), "cpu_max_s": round(max(cpu), 2),
            "critical_path_cpu_s": round(sum(max(c) for c in stages), 2),
            "two_worker_makespan_cpu_s": round(two, 2), "cpu_speedup_2_over_1": round(one / two, 2)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--side", type=int, default=32768)
    ap.add_argument("--input")
    ap.add_argument("--raw")
    ap.add_argument("--tasks", type=int, default=8)
    ap.add_argument("--work", default="/tmp/lenswave_dask")
    ap.add_argument("--cli", default=str(REPO / "build" / "cli" / "lenswave"))
    ap.add_argument("--rounds", type=int, default=1,
                    help="1 then 2 workers this many times, interleaved (the load of a shared machine shifts)")
    ap.add_argument("--reuse-build", action="store_true",
                    help="take WORK/one_machine.lws as the reference when it exists (no build timed)")
    args = ap.parse_args()
    import lenswave.distributed

    work = pathlib.Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    cli = os.path.abspath(args.cli)
    inp = args.input
    if not inp:
        inp = str(work / f"big_{args.side}.tif")
        if not os.path.exists(inp):
            subprocess.run([str(REPO / "build" / "bench" / "make_big_image"), inp, str(args.side)], check=True)
    options = dict(threads=1)
    if args.raw:
        options["raw"] = args.raw
    raw_flags = ["--raw", args.raw] if args.raw else []

    one_machine = None
    if not (args.reuse_build and (work / "one_machine.lws").exists()):
        t = time.monotonic()
        subprocess.run([cli, "build", inp, *raw_flags, "--threads", "1", "--quiet", "-o", str(work / "one_machine.lws")],
                       check=True)
        one_machine = round(time.monotonic() - t, 1)
    reference = sha256(work / "one_machine.lws")
    result = {"input": inp, "tasks": args.tasks, "one_machine_build_s": one_machine,
              "load_before": os.getloadavg()[0]}
    speedups = []
    for r, n in ((r, n) for r in range(args.rounds) for n in (1, 2)):
        store = work / f"workers_{n}.lws"
        for p in (store, pathlib.Path(f"{store}.parts"), pathlib.Path(f"{store}.plan.json")):
            shutil.rmtree(p, ignore_errors=True) if p.is_dir() else p.unlink(missing_ok=True)

        timings = []

        def run(client):
            t = time.monotonic()
            lenswave.distributed.build(inp, store, client, tasks=args.tasks, cli=cli, timings=timings, **options)
            return time.monotonic() - t

        load = os.getloadavg()[0]
        wall = with_workers(n, work, run)
        result[f"workers_{n}_s"] = round(wall, 1)
        result[f"workers_{n}_load_before"] = load
        result[f"workers_{n}_tasks"] = cpu_figures(timings)
        result[f"workers_{n}_identical"] = sha256(store) == reference
        print(f"round {r}: {n} worker(s): {wall:.1f} s (load {load:.2f}), byte-identical to build: "
              f"{result[f'workers_{n}_identical']}, tasks' CPU {result[f'workers_{n}_tasks']['cpu_sum_s']} s",
              file=sys.stderr)
        if n == 2:
            speedups.append(round(result["workers_1_s"] / result["workers_2_s"], 2))
    result["speedup_2_over_1"] = speedups[-1]
    result["speedup_2_over_1_by_round"] = speedups
    result["load_after"] = os.getloadavg()[0]
    result["uptime"] = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    print(json.dumps(result))


if __name__ == "__main__":
    main()
