"""Reads an OME-Zarr export back with Debian's python3-zarr (not Lenswave)
and compares it with what export_zarr_test.cpp expects.

Usage: read_ome_zarr.py OUT.zarr EXPECTED_DIR
EXPECTED_DIR/manifest.json: {"axes": [...], "levels": [{"dtype", "shape",
"scale", "translation"}...]}; EXPECTED_DIR/K.f32: level K as `lenswave
reconstruct --level K` gives it (converted to the level's type), float32
little-endian, C order in the array's shape. Prints one line per problem
and exits 1; exits 0 when every scale matches exactly.
"""
import json
import sys

try:
    import numpy as np
    import zarr
except ImportError as e:
    sys.exit(f"read_ome_zarr.py: {e} (install python3-zarr: tools/install_deps.sh)")


def main(out, expected_dir):
    want = json.load(open(f"{expected_dir}/manifest.json"))
    group = zarr.open_group(out, mode="r")
    problems = []
    ms = group.attrs["multiscales"]
    if len(ms) != 1 or ms[0]["version"] != "0.4":
        problems.append(f"multiscales: {ms!r}")
    ms = ms[0]
    if [a["name"] for a in ms["axes"]] != want["axes"]:
        problems.append(f"axes {ms['axes']!r}, want {want['axes']!r}")
    if [d["path"] for d in ms["datasets"]] != [str(k) for k in range(len(want["levels"]))]:
        problems.append(f"datasets {[d['path'] for d in ms['datasets']]!r}")
    for k, lw in enumerate(want["levels"]):
        d = ms["datasets"][k]
        t = {c["type"]: c[c["type"]] for c in d["coordinateTransformations"]}
        if t.get("scale") != lw["scale"]:
            problems.append(f"level {k}: scale {t.get('scale')}, want {lw['scale']}")
        if t.get("translation", [0] * len(lw["scale"])) != lw["translation"]:
            problems.append(f"level {k}: translation {t.get('translation')}, want {lw['translation']}")
        a = group[d["path"]]
        if a.dtype != np.dtype(lw["dtype"]):
            problems.append(f"level {k}: dtype {a.dtype}, want {lw['dtype']}")
        if list(a.shape) != lw["shape"]:
            problems.append(f"level {k}: shape {a.shape}, want {lw['shape']}")
            continue
        if a.chunks[-2:] != (256, 256) or any(c != 1 for c in a.chunks[:-2]):
            problems.append(f"level {k}: chunks {a.chunks}")
        if a.compressor is None or a.compressor.codec_id != "zlib":
            problems.append(f"level {k}: compressor {a.compressor}")
        got = a[...].astype(np.float32)
        ref = np.fromfile(f"{expected_dir}/{k}.f32", "<f4").reshape(lw["shape"])
        if not np.array_equal(got, ref):
            bad = np.argwhere(got != ref)
            problems.append(f"level {k}: {len(bad)} samples differ, first at {tuple(bad[0])}: "
                            f"{got[tuple(bad[0])]} != {ref[tuple(bad[0])]}")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
