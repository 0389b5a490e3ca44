#!/usr/bin/python3
"""Start-up cost of the lenswave program, before against after: ROUNDS
interleaved runs of `lenswave ARGS...` with each binary (before, after,
before, ...), the median wall time and CPU time (user + system, the
child's rusage) of each, their ratios, and how many shared libraries each
run initialises (LD_DEBUG=libs "calling init", both execs of the huge-page
re-exec counted) and ldd lists.

    bench/cli_startup.py --before /work/main/build/cli/lenswave --after build/cli/lenswave [--rounds 20] info S.lws

Figures: one run, ratios; the machine is shared (the load is printed).
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import time


def run_once(binary, args):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run([binary, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def libraries(binary, args):
    env = dict(os.environ, LD_DEBUG="libs")
    err = subprocess.run([binary, *args], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True).stderr
    ldd = subprocess.run(["ldd", binary], capture_output=True, text=True).stdout
    return {"inits": err.count("calling init:"), "libcurl_loads": err.count("find library=libcurl"),
            "ldd": len([l for l in ldd.splitlines() if l.strip()])}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--before", required=True)
    ap.add_argument("--after", required=True)
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("args", nargs="+")
    a = ap.parse_args()
    times = {"before": [], "after": []}
    load = os.getloadavg()[0]
    for _ in range(2):  # warm the page cache
        run_once(a.before, a.args)
        run_once(a.after, a.args)
    for _ in range(a.rounds):
        for which in ("before", "after"):
            times[which].append(run_once(getattr(a, which), a.args))
    out = {"command": a.args, "rounds": a.rounds, "load_before": load}
    for which in ("before", "after"):
        out[which] = {"wall_ms": round(1e3 * statistics.median(w for w, _ in times[which]), 2),
                      "cpu_ms": round(1e3 * statistics.median(c for _, c in times[which]), 2),
                      **libraries(getattr(a, which), a.args)}
    out["wall_ratio_after_over_before"] = round(out["after"]["wall_ms"] / out["before"]["wall_ms"], 3)
    out["cpu_ratio_after_over_before"] = round(out["after"]["cpu_ms"] / out["before"]["cpu_ms"], 3)
    out["load_after"] = os.getloadavg()[0]
    print(json.dumps(out))


if __name__ == "__main__":
    main()
