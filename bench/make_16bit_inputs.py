#!/usr/bin/python3
"""16-bit bench inputs, written as binary PGM by numpy (OpenImageIO 2.4
writes 16-bit PNM wrongly, so the reference codecs are never given its
files): a synthetic terrain map and an MRI-sized synthetic volume.

  make_16bit_inputs.py map OUT.pgm [W H]          fractal terrain, 0..~9000 ("metres")
  make_16bit_inputs.py volume DIR [W H D]         ellipsoid head + texture + noise, slice_NNN.pgm
"""
import os
import sys

import numpy as np


def write_pgm(path, a):
    a = np.asarray(a, dtype=">u2")
    with open(path + ".tmp", "wb") as f:
        f.write(b"P5\n%d %d\n65535\n" % (a.shape[1], a.shape[0]))
        f.write(a.tobytes())
    os.replace(path + ".tmp", path)


def terrain(w, h, seed=5):
    # 1/f^2.2 spectral synthesis (fractional Brownian surface), then an
    # erosion-like power curve and a sea level clipped at 0.
    rng = np.random.default_rng(seed)
    fy = np.fft.fftfreq(h)[:, None]
    fx = np.fft.rfftfreq(w)[None, :]
    f = np.sqrt(fx * fx + fy * fy)
    f[0, 0] = 1
    spec = (rng.normal(size=f.shape) + 1j * rng.normal(size=f.shape)) / f ** 1.1
    spec[0, 0] = 0
    z = np.fft.irfft2(spec, s=(h, w))
    z = (z - z.min()) / (z.max() - z.min())
    z = np.clip(z - 0.35, 0, None) / 0.65
    return np.round(9000 * z ** 1.6 + rng.normal(0, 1.5, z.shape).clip(-4, 4) * (z > 0)).clip(0, 65535)


def volume(w, h, d, seed=3):
    # The viewer bench's MRI-sized volume (bench/viewer_frames.sh), d slices of it.
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w].astype(np.float32)
    for z in range(d):
        r = 0.35 + 0.1 * np.sin(z / 300 * np.pi)
        dd = ((x - w / 2) / (w * r)) ** 2 + ((y - h / 2) / (h * r)) ** 2
        v = 3000 * np.exp(-2 * dd) + 400 * np.sin(x / 9 + z / 20) * (dd < 1) + rng.normal(0, 60, dd.shape)
        yield np.clip(np.round(v + 500), 0, 65535)


if __name__ == "__main__":
    what, out = sys.argv[1], sys.argv[2]
    if what == "map":
        w, h = (int(sys.argv[3]), int(sys.argv[4])) if len(sys.argv) > 4 else (2048, 1024)
        write_pgm(out, terrain(w, h))
    elif what == "volume":
        w, h, d = (int(v) for v in sys.argv[3:6]) if len(sys.argv) > 5 else (300, 370, 64)
        os.makedirs(out, exist_ok=True)
        for z, s in enumerate(volume(w, h, d)):
            write_pgm(os.path.join(out, "slice_%03d.pgm" % z), s)
    else:
        sys.exit("make_16bit_inputs.py: map | volume, got " + what)
