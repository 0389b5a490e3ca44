#!/usr/bin/python3
"""The Python module against PyWavelets, same float32 array, one run.

lenswave.decompose / lenswave.reconstruct against pywt.wavedec2 /
pywt.waverec2 (mode 'symmetric'), 5 levels, for bior2.2 (both libraries'),
haar and Daubechies-4 (lenswave 'd4', pywt 'db2'); Lenswave on 1 thread and
on all cores. Then the longest stall of the main thread while another thread decomposes
(about the whole call if the GIL were held).

  usage: PYTHONPATH=build/python bench/python_vs_pywt.py [--size 4096] [--levels 5] [--repeats 3]
"""
import argparse
import os
import threading
import time

import numpy as np
import pywt

import lenswave

PAIRS = [("bior2.2", "bior2.2"), ("haar", "haar"), ("d4", "db2")]


def median_time(f, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return sorted(times)[len(times) // 2], out


def stall_while(f, repeats):
    """Runs f in another thread; returns the median of (its time, the longest
    gap between two steps of a loop in this thread meanwhile)."""
    calls, stalls = [], []
    for _ in range(repeats):
        done, span = threading.Event(), {}

        def worker():
            t0 = time.perf_counter()
            f()
            span["call"] = time.perf_counter() - t0
            done.set()

        t = threading.Thread(target=worker)
        t.start()
        last, stall = time.perf_counter(), 0.0
        while not done.is_set():
            now = time.perf_counter()
            stall, last = max(stall, now - last), now
        t.join()
        calls.append(span["call"])
        stalls.append(stall)
    return sorted(calls)[repeats // 2], sorted(stalls)[repeats // 2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=4096)
    ap.add_argument("--levels", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    n, L = a.size, a.levels
    rng = np.random.default_rng(7)
    y, x = np.mgrid[0:n, 0:n].astype(np.float32)
    img = (128 + 100 * np.sin(x * 0.01) * np.cos(y * 0.013) + rng.uniform(-8, 8, (n, n))).astype(np.float32)
    mpix = n * n / 1e6
    cores = os.cpu_count()
    print(f"{n}x{n} float32, {L} levels, MPix/s (median of {a.repeats}); lenswave {lenswave.__version__} from "
          f"{lenswave.__file__}, PyWavelets {pywt.__version__}, {cores} cores")
    print(f"{'filter':22}{'decompose':>11}{'reconstruct':>13}{'dec ratio':>11}{'rec ratio':>11}")
    for lw_name, pw_name in PAIRS:
        t_pd, coeffs = median_time(lambda: pywt.wavedec2(img, pw_name, mode="symmetric", level=L), a.repeats)
        t_pr, back = median_time(lambda: pywt.waverec2(coeffs, pw_name, mode="symmetric"), a.repeats)
        assert np.allclose(back[:n, :n], img, atol=1e-2)
        print(f"{'pywt ' + pw_name:22}{mpix / t_pd:11.1f}{mpix / t_pr:13.1f}")
        for threads in (1, 0):
            t_ld, c = median_time(lambda: lenswave.decompose(img, lw_name, L, threads=threads), a.repeats)
            t_lr, back = median_time(lambda: lenswave.reconstruct(c, lw_name, L, threads=threads), a.repeats)
            assert c.shape == img.shape and np.allclose(back, img, atol=1e-2)
            label = f"lenswave {lw_name}, {threads or cores}t"
            print(f"{label:22}{mpix / t_ld:11.1f}{mpix / t_lr:13.1f}{t_pd / t_ld:10.1f}x{t_pr / t_lr:10.1f}x")
    # The GIL: while another thread decomposes, this one keeps running
    # Python. Its longest stall is about the call's length if the GIL is held;
    # time.sleep for as long gives the machine's own scheduling stalls.
    call = stall_while(lambda: lenswave.decompose(img, "bior2.2", L, threads=1), a.repeats)
    rest = stall_while(lambda: time.sleep(call[0]), a.repeats)
    print(f"GIL: while another thread runs a {call[0] * 1e3:.0f} ms decompose this one stalls at most "
          f"{call[1] * 1e3:.1f} ms (median of {a.repeats}); {rest[1] * 1e3:.1f} ms while it sleeps as long")

if __name__ == "__main__":
    main()
