"""Shared helpers: the built command line, and uncompressed TIFF files
(read and written here, so comparing with the command line needs no image
library beyond numpy; OpenImageIO reads them and oiiotool writes them)."""
import os
import pathlib
import struct
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("LENSWAVE_CLI", str(REPO / "build" / "cli" / "lenswave"))


def run_cli(*args, check=True):
    """Runs `lenswave ARGS`; returns the CompletedProcess (text)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"lenswave {' '.join(map(str, args))} failed: {p.stderr}")
    return p


def cli_error(*args):
    """The one-line message of a failing command, without 'lenswave: <command>: '."""
    p = run_cli(*args, check=False)
    assert p.returncode != 0, f"lenswave {args} should have failed"
    line = p.stderr.rstrip("\n")
    assert "\n" not in line, line
    prefix = f"lenswave: {args[0]}: "
    assert line.startswith(prefix), line
    return line[len(prefix):]


_TIFF_TYPES = {np.dtype(np.uint8): (8, 1), np.dtype(np.uint16): (16, 1), np.dtype(np.float32): (32, 3)}


def write_tiff(path, a):
    """(H, W) or (H, W, C) uint8/uint16/float32 as a baseline uncompressed
    little-endian TIFF, one strip."""
    a = np.ascontiguousarray(a)
    h, w = a.shape[:2]
    c = a.shape[2] if a.ndim == 3 else 1
    bits, fmt = _TIFF_TYPES[a.dtype]
    data = a.astype(a.dtype.newbyteorder("<")).tobytes()
    bits_at = 8 + len(data)  # BitsPerSample values (c shorts) after the data, then the IFD
    ifd_at = bits_at + 2 * c + (2 * c) % 4
    entries = [(256, 4, 1, w), (257, 4, 1, h), (258, 3, c, bits if c == 1 else bits_at), (259, 3, 1, 1),
               (262, 3, 1, 2 if c >= 3 else 1), (273, 4, 1, 8), (277, 3, 1, c), (278, 4, 1, h),
               (279, 4, 1, len(data)), (284, 3, 1, 1), (339, 3, 1, fmt)]
    if c == 2 or c > 3:
        entries.append((338, 3, 1, 0))  # ExtraSamples: unspecified (c - 3 or 1 of them, one listed)
        entries.sort()
    out = bytearray(struct.pack("<2sHI", b"II", 42, ifd_at)) + data
    out += struct.pack("<%dH" % c, *([bits] * c)) + b"\0" * ((2 * c) % 4)
    out += struct.pack("<H", len(entries))
    for tag, typ, count, value in entries:
        out += struct.pack("<HHI", tag, typ, count) + (struct.pack("<HH", value, 0) if typ == 3 and count == 1
                                                      else struct.pack("<I", value))
    out += struct.pack("<I", 0)
    pathlib.Path(path).write_bytes(bytes(out))


def read_tiff(path):
    """An uncompressed, chunky TIFF (as `oiiotool --compression none` writes) as an array."""
    raw = pathlib.Path(path).read_bytes()
    e = "<" if raw[:2] == b"II" else ">"
    (ifd,) = struct.unpack_from(e + "I", raw, 4)
    (n,) = struct.unpack_from(e + "H", raw, ifd)
    tags = {}
    for k in range(n):
        tag, typ, count = struct.unpack_from(e + "HHI", raw, ifd + 2 + 12 * k)
        if typ not in (1, 3, 4):
            continue  # text, rationals: not needed here
        size, code = {1: (1, "B"), 3: (2, "H"), 4: (4, "I")}[typ]
        at = ifd + 2 + 12 * k + 8
        if size * count > 4:
            (at,) = struct.unpack_from(e + "I", raw, at)
        tags[tag] = struct.unpack_from(e + code * count, raw, at)
    assert tags.get(259, (1,))[0] == 1 and tags.get(284, (1,))[0] == 1, "compressed or planar TIFF"
    w, h, c = tags[256][0], tags[257][0], tags.get(277, (1,))[0]
    bits, fmt = tags[258][0], tags.get(339, (1,))[0]
    dt = np.dtype({(8, 1): "u1", (16, 1): "u2", (32, 3): "f4"}[(bits, fmt)]).newbyteorder(e)
    data = b"".join(raw[o:o + s] for o, s in zip(tags[273], tags[279]))
    a = np.frombuffer(data, dt, w * h * c).reshape((h, w, c) if c > 1 else (h, w))
    return a.astype(dt.newbyteorder("="))


def cli_image(tmp_path, *args):
    """Runs a command writing a TIFF (-o), rewrites it uncompressed with
    oiiotool (samples unchanged) and returns it as an array."""
    tif = tmp_path / "cli_out.tif"
    run_cli(*args, "-o", tif)
    plain = tmp_path / "cli_plain.tif"
    subprocess.run(["oiiotool", str(tif), "--compression", "none", "-o", str(plain)], check=True, capture_output=True)
    return read_tiff(plain)


def smooth_image(h, w, channels=0, dtype=np.uint8, seed=0):
    """A photograph-like test image: smooth gradients, an edge and noise, full range."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    shape = (h, w) if channels == 0 else (h, w, channels)
    base = 0.5 + 0.3 * np.sin(x / 7.0) * np.cos(y / 11.0) + 0.2 * (x > w / 2)
    if channels:
        base = base[..., None] * np.linspace(0.6, 1.0, channels)
    v = np.clip(base + 0.05 * rng.standard_normal(shape), 0, 1)
    if dtype == np.uint8:
        return np.round(v * 255).astype(np.uint8)
    if dtype == np.uint16:
        return np.round(v * 65535).astype(np.uint16)
    return (v * 1000 - 200).astype(dtype)


@pytest.fixture
def lenswave():
    import lenswave as lw
    return lw
