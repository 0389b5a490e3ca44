"""`lenswave export STORE -o out.zarr` read back by Debian's python3-zarr,
not by Lenswave: every scale equals Store.reconstruct(K) (`lenswave
reconstruct --level K`) of every slice, with the OME-Zarr 0.4 metadata
napari and QuPath read (issue 22 item 3)."""
import json

import numpy as np
import pytest

from conftest import run_cli, smooth_image

try:
    import zarr
except ImportError as e:  # a failure, never a skip: CI installs it
    raise ImportError(f"{e}: python3-zarr is missing (tools/install_deps.sh installs it)") from e


@pytest.mark.parametrize("dtype,channels,slices,filter", [
    (np.uint8, 3, 2, "bior2.2"),     # c, z, y, x; integer transform (.lws)
    (np.uint16, 0, 1, "haar"),       # y, x
    (np.float32, 0, 3, "d4"),        # float input: <f4 at level 0 too
])
def test_export_reads_back_as_every_level(lenswave, tmp_path, dtype, channels, slices, filter):
    h, w = 300, 270
    stack = np.stack([smooth_image(h, w, channels, dtype, seed=z) for z in range(slices)])
    if channels == 0:
        stack = stack[..., None]
    s = lenswave.build(stack, tmp_path / "s.lws", filter, 3, spacing=(0.5, 0.25, 2.0))
    out = tmp_path / "s.zarr"
    run_cli("export", s.path, "-o", out, "-q")

    group = zarr.open_group(str(out), mode="r")
    ms = group.attrs["multiscales"][0]
    assert ms["version"] == "0.4"
    names = [a["name"] for a in ms["axes"]]
    assert names == ["c"] * (channels > 1) + ["z"] * (slices > 1) + ["y", "x"]
    assert [d["path"] for d in ms["datasets"]] == ["0", "1", "2", "3"]
    for k, d in enumerate(ms["datasets"]):
        scale = d["coordinateTransformations"][0]
        assert scale["type"] == "scale"
        assert scale["scale"][-2:] == [0.25 * 2 ** k, 0.5 * 2 ** k]
        a = group[d["path"]]
        assert a.chunks[-2:] == (256, 256) and all(c == 1 for c in a.chunks[:-2])
        assert a.dtype == (np.dtype(dtype) if k == 0 else np.float32)
        assert json.loads((out / d["path"] / ".zarray").read_text())["dimension_separator"] == "/"
        got = a[...]
        for z in range(slices):
            want = s.reconstruct(k, slice=z)  # (H, W[, C])
            if want.ndim == 2:
                want = want[..., None]
            for c in range(want.shape[2]):
                index = (c,) * (channels > 1) + (z,) * (slices > 1)
                np.testing.assert_array_equal(got[index], want[..., c], err_msg=f"level {k} slice {z} channel {c}")


def test_export_refuses_what_is_in_the_way(lenswave, tmp_path):
    s = lenswave.build(smooth_image(64, 64), tmp_path / "s.lws", "haar", 2)
    taken = tmp_path / "taken.zarr"
    taken.write_text("a file")
    p = run_cli("export", s.path, "-o", taken, "-q", check=False)
    assert p.returncode != 0 and "not an OME-Zarr folder" in p.stderr
    assert taken.read_text() == "a file"
