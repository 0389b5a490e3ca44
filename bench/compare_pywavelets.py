#!/usr/bin/python3
"""Lenswave vs PyWavelets on the same float32 image, in one run.

Runs `lenswave bench transform` (1 and 2 threads) and PyWavelets'
wavedec2/waverec2 (bior2.2, mode 'symmetric', 5 levels; Debian's
python3-pywt) on a W x H float32 image and prints MPix/s and ratios.

  usage: bench/compare_pywavelets.py [--size 8192] [--levels 5] [--lenswave build/cli/lenswave]
"""
import argparse
import json
import subprocess
import time

import numpy as np
import pywt


def pywt_rates(size, levels, repeats):
    rng = np.random.default_rng(7)
    y, x = np.mgrid[0:size, 0:size].astype(np.float32)
    img = (128 + 100 * np.sin(x * 0.01) * np.cos(y * 0.013) + rng.uniform(-8, 8, (size, size))).astype(np.float32)
    dec, rec = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        coeffs = pywt.wavedec2(img, "bior2.2", mode="symmetric", level=levels)
        dec.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        back = pywt.waverec2(coeffs, "bior2.2", mode="symmetric")
        rec.append(time.perf_counter() - t0)
    assert back.dtype == np.float32 and np.allclose(back[:size, :size], img, atol=1e-2)
    mpix = size * size / 1e6
    return mpix / sorted(dec)[len(dec) // 2], mpix / sorted(rec)[len(rec) // 2]


def lenswave(binary, size, levels, threads):
    out = subprocess.run([binary, "bench", "transform", "--width", str(size), "--height", str(size),
                          "--levels", str(levels), "--filter", "bior2.2", "--threads", str(threads)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=8192)
    ap.add_argument("--levels", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--lenswave", default="build/cli/lenswave")
    a = ap.parse_args()
    py_dec, py_rec = pywt_rates(a.size, a.levels, a.repeats)
    one = lenswave(a.lenswave, a.size, a.levels, 1)
    two = lenswave(a.lenswave, a.size, a.levels, 2)
    print(f"{a.size}x{a.size} float32, bior2.2, {a.levels} levels (MPix/s, median of runs)")
    print(f"{'':24}{'decompose':>12}{'reconstruct':>13}")
    print(f"{'PyWavelets ' + pywt.__version__:24}{py_dec:12.1f}{py_rec:13.1f}")
    for r in (one, two):
        print(f"{'Lenswave, %d thread(s)' % r['threads']:24}{r['decompose_mpix_s']:12.1f}{r['reconstruct_mpix_s']:13.1f}")
    print(f"ratio Lenswave 1 thread / PyWavelets: decompose {one['decompose_mpix_s'] / py_dec:.1f}x, "
          f"reconstruct {one['reconstruct_mpix_s'] / py_rec:.1f}x")
    print(f"ratio 2 threads / 1 thread: decompose {two['decompose_mpix_s'] / one['decompose_mpix_s']:.2f}x, "
          f"reconstruct {two['reconstruct_mpix_s'] / one['reconstruct_mpix_s']:.2f}x")
    print(f"ROI {one['roi_window']}: {one['roi_us']:.0f} us (median, 1 thread)")


if __name__ == "__main__":
    main()
