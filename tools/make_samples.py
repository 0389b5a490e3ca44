#!/usr/bin/python3
"""Generates the synthetic samples shipped in samples/ (no real volume or
time-lapse data can be downloaded here):

  samples/head_phantom/slice_NNN.png  32 slices, 256x256, 16-bit gray: a 3D
      Shepp-Logan head phantom in CT-like units (0..4095) with soft edges,
      texture and noise, spacing 1 x 1 x 3 mm;
  samples/monthly_globe/month_NN.png  12 frames, 512x256, 8-bit RGB: a
      procedural planet whose snow and vegetation follow the seasons (a
      stand-in for monthly global mosaics).

Needs numpy (Debian python3-numpy) and oiiotool (openimageio-tools).
  usage: tools/make_samples.py [samples-folder]
"""
import os
import subprocess
import sys
import tempfile

import numpy as np


def write(path, img):
    """Writes img (uint8 HxWx3 or uint16 HxW) via a PNM file and oiiotool."""
    with tempfile.NamedTemporaryFile(suffix=".pnm", delete=False) as f:
        if img.ndim == 2:
            f.write(b"P5\n%d %d\n65535\n" % (img.shape[1], img.shape[0]))
            f.write(img.astype(">u2").tobytes())
        else:
            f.write(b"P6\n%d %d\n255\n" % (img.shape[1], img.shape[0]))
            f.write(img.astype(np.uint8).tobytes())
        tmp = f.name
    subprocess.run(["oiiotool", tmp, "-o", path], check=True)
    os.unlink(tmp)


def smooth_noise(shape, scale, rng):
    """Band-limited noise by filtering white noise in the Fourier domain."""
    n = rng.standard_normal(shape)
    freqs = np.meshgrid(*[np.fft.fftfreq(s) for s in shape], indexing="ij")
    r2 = sum(f * f for f in freqs)
    out = np.real(np.fft.ifftn(np.fft.fftn(n) * np.exp(-r2 * (scale ** 2) * 20)))
    return out / (out.std() + 1e-12)


def head_phantom(folder, rng):
    # (value, a, b, c, x0, y0, z0, angle) of the 3D Shepp-Logan phantom (Kak & Slaney, modified).
    ellipsoids = [
        (1.0, .69, .92, .90, 0, 0, 0, 0), (-.8, .6624, .874, .88, 0, -.0184, 0, 0),
        (-.2, .11, .31, .22, .22, 0, -.25, -18), (-.2, .16, .41, .21, -.22, 0, -.25, 18),
        (.1, .21, .25, .35, 0, .35, -.25, 0), (.1, .046, .046, .046, 0, .1, -.25, 0),
        (.1, .046, .046, .02, 0, -.1, -.25, 0), (.1, .046, .023, .02, -.08, -.605, -.25, 0),
        (.1, .023, .023, .1, 0, -.606, -.25, 0), (.1, .023, .046, .1, .06, -.605, -.25, 0)]
    n, depth = 256, 32
    zs = np.linspace(-0.6, 0.6, depth)
    y, x = np.mgrid[-1:1:n * 1j, -1:1:n * 1j]
    texture = smooth_noise((depth, n, n), 6.0, rng)
    os.makedirs(folder, exist_ok=True)
    for k, z in enumerate(zs):
        vol = np.zeros((n, n))
        for v, a, b, c, x0, y0, z0, ang in ellipsoids:
            t = np.deg2rad(ang)
            xr = (x - x0) * np.cos(t) + (y - y0) * np.sin(t)
            yr = -(x - x0) * np.sin(t) + (y - y0) * np.cos(t)
            d = (xr / a) ** 2 + (yr / b) ** 2 + ((z - z0) / c) ** 2
            vol += v / (1 + np.exp(np.clip((d - 1) * 40, -50, 50)))  # soft edge
        img = 1000 + 2400 * vol + 60 * texture[k] * (vol > 0.05) + rng.normal(0, 15, (n, n))
        write(os.path.join(folder, "slice_%03d.png" % k), np.clip(img, 0, 4095).astype(np.uint16))


def monthly_globe(folder, rng):
    w, h = 512, 256
    height = smooth_noise((h, w), 25.0, rng) + 0.35 * smooth_noise((h, w), 6.0, rng) + 0.1 * smooth_noise((h, w), 1.5, rng)
    lat = np.linspace(90, -90, h)[:, None] * np.ones((1, w))
    land = height > 0.35
    os.makedirs(folder, exist_ok=True)
    for m in range(12):
        season = np.cos(2 * np.pi * (m - 0.5) / 12)  # +1 in January (northern winter)
        snow_north = 62 - 18 * season
        snow_south = -62 - 18 * season
        green = np.clip(1 - np.abs(lat - 10 * season) / 50, 0, 1) * (0.6 + 0.4 * -season * np.sign(lat))
        img = np.zeros((h, w, 3))
        ocean = np.stack([10 + 20 * height, 40 + 30 * height, 90 + 40 * height], -1)
        ground = np.stack([120 - 60 * green + 30 * height, 100 + 60 * green, 60 + 10 * height], -1)
        snow = ((lat > snow_north) | (lat < snow_south) | (height > 2.2 - 0.3 * season * np.sign(lat)))[..., None]
        img = np.where(land[..., None], ground, ocean)
        img = np.where(snow & land[..., None], 235, img)
        img = np.where(snow & ~land[..., None] & (np.abs(lat) > 70)[..., None], 220, img)
        clouds = np.clip((smooth_noise((h, w), 8.0, rng) - 1.2) * 0.8, 0, 0.8)[..., None]
        img = img * (1 - clouds) + 250 * clouds
        write(os.path.join(folder, "month_%02d.png" % (m + 1)), np.clip(img, 0, 255))


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "samples")
    rng = np.random.default_rng(20140601)
    head_phantom(os.path.join(root, "head_phantom"), rng)
    monthly_globe(os.path.join(root, "monthly_globe"), rng)


if __name__ == "__main__":
    main()
