#!/usr/bin/python3
"""CPU time of a planned build's tasks against the one-machine build, for a
wide image that the planner cuts into column blocks, with this checkout's
binary and (--base) another one (main's, whose planner cuts rows only), in
interleaved rounds: per round and binary, `build`'s CPU (user + system,
every thread), the plan's task count and grid, the sum of its tasks' CPU
(each `build-task` run one after another, its rusage), the merge's, and
whether the merged store is byte-identical (SHA-256) to the build's.
Prints the medians of (sum of task CPU) / (build CPU), with and without
the merge. The machine is shared: only ratios within one run count.

    bench/column_blocks_cpu.py [--width 32768] [--height 8192] [--tasks 64]
        [--min-task-samples S] [--base /work/main/build/cli/lenswave] [--rounds 3] [--tiff] [--work DIR]

Input: a WIDTH x HEIGHT 8-bit raw file of smooth-ish rows (each row the
first one shifted), or with --tiff the same pixels as a tiled TIFF
(gdal_translate, 256x256 tiles), which the blocks read tile by tile; or
--input IMAGE, an existing image (e.g. bench/dask_workers.py's striped
32768x32768 TIFF, which main's planner cut into 2 x 4 blocks at --tasks 8).
"""
import argparse
import hashlib
import json
import os
import pathlib
import shutil
import statistics
import subprocess
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[1]


def sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def cpu_of(cmd):
    """Runs cmd; its CPU seconds (user + system, all threads)."""
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(p.pid, 0)
    err = p.stderr.read().decode()
    p.stderr.close()
    if status != 0:
        sys.exit(f"{' '.join(cmd)} failed: {err}")
    return usage.ru_utime + usage.ru_stime


def make_input(work, w, h, tiff):
    import numpy as np

    raw = work / "in.raw"
    rng = np.random.default_rng(1)
    row = rng.integers(0, 256, w, dtype=np.uint8)
    with open(raw, "wb") as f:
        for y in range(h):
            f.write(np.roll(row, -y).tobytes())
    if not tiff:
        return [str(raw), "--raw", f"{w}x{h}x1:uint8"]
    vrt = work / "in.vrt"
    vrt.write_text(
        f'<VRTDataset rasterXSize="{w}" rasterYSize="{h}"><VRTRasterBand dataType="Byte" band="1" '
        f'subClass="VRTRawRasterBand"><SourceFilename relativetoVRT="1">in.raw</SourceFilename>'
        f"<ImageOffset>0</ImageOffset><PixelOffset>1</PixelOffset><LineOffset>{w}</LineOffset>"
        f"</VRTRasterBand></VRTDataset>"
    )
    tif = work / "in.tif"
    subprocess.run(["gdal_translate", "-q", "-co", "TILED=YES", "-co", "BLOCKXSIZE=256", "-co", "BLOCKYSIZE=256",
                    "-co", "BIGTIFF=YES", str(vrt), str(tif)], check=True)
    raw.unlink()
    vrt.unlink()
    return [str(tif)]


def one_round(binary, tag, inputs, work, tasks, min_samples):
    one = work / f"one-{tag}.lws"
    build = cpu_of([binary, "build", *inputs, "-o", str(one), "-q"])
    out = work / f"out-{tag}.lws"
    shutil.rmtree(str(out) + ".parts", ignore_errors=True)
    plan_path = work / f"out-{tag}.lws.plan.json"
    cpu_of([binary, "plan", *inputs, "-o", str(out), "--tasks", str(tasks), "--plan", str(plan_path)] +
           ([] if min_samples is None else ["--min-task-samples", str(min_samples)]))
    plan = json.loads(plan_path.read_text())
    stage0 = [t for t in plan["tasks"] if t["stage"] == 0]
    rows = len({tuple(t.get("rows", [0, 0])) for t in stage0})
    cols = len({tuple(t.get("cols", [0, 0])) for t in stage0})
    task_cpu = [cpu_of([binary, "build-task", str(plan_path), str(t["id"])]) for t in plan["tasks"]]
    merge = cpu_of([binary, "merge", str(plan_path)])
    same = sha256(one) == sha256(out)
    one.unlink()
    out.unlink()
    shutil.rmtree(str(out) + ".parts", ignore_errors=True)
    return {"build": build, "tasks": sum(task_cpu), "largest": max(task_cpu), "merge": merge, "count": len(task_cpu),
            "stages": plan["stages"], "grid": f"{rows}x{cols}", "identical": same}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--width", type=int, default=32768)
    ap.add_argument("--height", type=int, default=8192)
    ap.add_argument("--tasks", type=int, default=64)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--min-task-samples", type=int, help="as for plan (default: plan's)")
    ap.add_argument("--base", default="/work/main/build/cli/lenswave")
    ap.add_argument("--binary", default=str(REPO / "build/cli/lenswave"))
    ap.add_argument("--tiff", action="store_true")
    ap.add_argument("--input", help="an existing image instead of the generated one (--width, --height, --tiff unused)")
    ap.add_argument("--work")
    a = ap.parse_args()
    work = pathlib.Path(a.work or tempfile.mkdtemp(prefix="lenswave_blocks_"))
    work.mkdir(parents=True, exist_ok=True)
    try:
        inputs = [os.path.abspath(a.input)] if a.input else make_input(work, a.width, a.height, a.tiff)
        shape = a.input if a.input else f"{a.width}x{a.height} {'tiled TIFF' if a.tiff else 'raw'}"
        print(f"{shape}, --tasks {a.tasks}, --min-task-samples {a.min_task_samples}; load {os.getloadavg()}")
        binaries = [("this", a.binary)] + ([("base", a.base)] if a.base else [])
        ratios = {tag: [] for tag, _ in binaries}
        for r in range(a.rounds):
            for tag, binary in (binaries if r % 2 == 0 else binaries[::-1]):
                x = one_round(binary, tag, inputs, work, a.tasks, a.min_task_samples)
                ratios[tag].append((x["tasks"] / x["build"], (x["tasks"] + x["merge"]) / x["build"]))
                print(f"round {r} {tag}: build {x['build']:.2f} s CPU; {x['count']} tasks in {x['stages']} stages "
                      f"(stage 0 grid {x['grid']}): {x['tasks']:.2f} s (largest {x['largest']:.2f}), merge "
                      f"{x['merge']:.2f} s; tasks/build {x['tasks'] / x['build']:.3f}, with merge "
                      f"{(x['tasks'] + x['merge']) / x['build']:.3f}; identical {x['identical']}", flush=True)
        for tag, v in ratios.items():
            print(f"{tag}: median tasks/build {statistics.median(t for t, _ in v):.3f}, "
                  f"with merge {statistics.median(m for _, m in v):.3f}")
        print(f"load {os.getloadavg()}")
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
