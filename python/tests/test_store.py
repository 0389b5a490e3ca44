"""lenswave.open / lenswave.build / Store against the command line: the same
input through `lenswave build` and through lenswave.build must give stores
whose every output equals the command line's outputs, exactly."""
import numpy as np
import pytest

from conftest import cli_image, run_cli, smooth_image, write_tiff


def check_against_cli(lw, tmp_path, store_path, expected, level=2, at=(3, 2), levels_up=2, size=8):
    """Every read of the store equals the command line's output of the same store."""
    s = lw.open(store_path)
    back = s.reconstruct()
    assert back.flags.c_contiguous and back.dtype == expected.dtype and back.shape == expected.shape
    np.testing.assert_array_equal(back, expected)
    np.testing.assert_array_equal(cli_image(tmp_path, "reconstruct", store_path), back)
    coarse = s.reconstruct(level)
    assert coarse.dtype == np.float32 and coarse.flags.c_contiguous
    assert coarse.shape[:2] == tuple(-(-n // 2**level) for n in expected.shape[:2])
    np.testing.assert_array_equal(coarse, cli_image(tmp_path, "reconstruct", store_path, "--level", level))
    ctx = s.context(level)
    assert ctx.shape[:2] == (s.padded_shape[0] >> level, s.padded_shape[1] >> level)
    np.testing.assert_array_equal(ctx[:coarse.shape[0], :coarse.shape[1]], coarse)
    window = s.roi(level, at[0], at[1], size=size, levels_up=levels_up)
    assert window.shape[:2] == (size << levels_up, size << levels_up) and window.dtype == np.float32
    np.testing.assert_array_equal(
        window,
        cli_image(tmp_path, "roi", store_path, "--context-level", level, "--at", f"{at[0]},{at[1]}",
                        "--size", size, "--levels", levels_up))
    some = s.roi(level, at[0], at[1], size=size, levels_up=levels_up, keep=0.1)
    np.testing.assert_array_equal(
        some,
        cli_image(tmp_path, "roi", store_path, "--context-level", level, "--at", f"{at[0]},{at[1]}",
                        "--size", size, "--levels", levels_up, "--keep", 0.1))
    return s


@pytest.mark.parametrize("channels", [0, 3])
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_integer_image_from_array_equals_build_from_file(lenswave, tmp_path, channels, dtype):
    a = smooth_image(75, 101, channels, dtype)  # odd sizes: padded
    f = tmp_path / "in.tif"
    write_tiff(f, a)
    run_cli("build", f, "-o", tmp_path / "cli.lws", "--levels", 4, "--quiet")
    py = lenswave.build(a, tmp_path / "py.lws", levels=4, axes="yxc" if channels else None)
    assert py.shape == (75, 101) and py.levels == 4 and py.slices == 1
    assert py.channels == (channels or 1) and py.dtype == np.dtype(dtype)
    assert py.filter == "bior2.2" and py.transform == "integer"  # the command line's defaults
    assert py.channel_names == (("R", "G", "B") if channels else ("Y",))
    cli = lenswave.open(tmp_path / "cli.lws")
    for level in range(5):
        np.testing.assert_array_equal(py.reconstruct(level), cli.reconstruct(level))
    check_against_cli(lenswave, tmp_path, tmp_path / "py.lws", a)
    check_against_cli(lenswave, tmp_path, tmp_path / "cli.lws", a)


def test_float_image_and_openexr_store(lenswave, tmp_path):
    a = smooth_image(64, 96, 0, np.float32)
    write_tiff(tmp_path / "in.tif", a)
    for name in ("s.lws", "s.exr"):
        run_cli("build", tmp_path / "in.tif", "-o", tmp_path / f"cli_{name}", "--levels", 3, "--quiet")
        py = lenswave.build(a, tmp_path / f"py_{name}", levels=3)
        assert py.filter == "short-quadratic" and py.transform == "float" and py.dtype == np.float32
        cli = lenswave.open(tmp_path / f"cli_{name}")
        np.testing.assert_array_equal(py.reconstruct(), cli.reconstruct())
        # Float data: the CLI's float32 TIFF of level 0 is the same array.
        np.testing.assert_array_equal(py.reconstruct(),
                                      cli_image(tmp_path, "reconstruct", tmp_path / f"py_{name}"))
        check_against_cli(lenswave, tmp_path, tmp_path / f"py_{name}", py.reconstruct(), level=2)
        assert np.max(np.abs(py.reconstruct() - a)) < 1e-3  # the float transform, float32 arithmetic


def test_volume_from_array_and_from_files(lenswave, tmp_path):
    vol = np.stack([smooth_image(40, 48, 0, np.uint16, seed=k) for k in range(5)])
    files = []
    for k, s in enumerate(vol):
        files.append(tmp_path / f"slice_{k}.tif")
        write_tiff(files[-1], s)
    run_cli("build", *files, "-o", tmp_path / "cli.lws", "--spacing", "0.5,0.5,2", "--quiet")
    py = lenswave.build(vol, tmp_path / "py.lws", axes="zyx", spacing=(0.5, 0.5, 2))
    listed = lenswave.build([str(f) for f in files], tmp_path / "listed.lws", spacing=(0.5, 0.5, 2))
    assert py.slices == 5 and py.shape == (40, 48) and py.spacing == (0.5, 0.5, 2.0)
    cli = lenswave.open(tmp_path / "cli.lws")
    assert (cli.levels, cli.spacing, listed.levels) == (py.levels, py.spacing, py.levels)
    for k in range(5):
        np.testing.assert_array_equal(py.reconstruct(slice=k), vol[k])
        np.testing.assert_array_equal(listed.reconstruct(slice=k), vol[k])
        np.testing.assert_array_equal(py.reconstruct(1, slice=k), cli.reconstruct(1, slice=k))
        np.testing.assert_array_equal(py.roi(1, 1, 1, size=4, slice=k), cli.roi(1, 1, 1, size=4, slice=k))
    np.testing.assert_array_equal(cli_image(tmp_path, "reconstruct", tmp_path / "py.lws", "--slice", 3), vol[3])


def test_four_dimensional_stack_of_rgb(lenswave, tmp_path):
    stack = np.stack([smooth_image(32, 40, 3, np.uint8, seed=k) for k in range(3)])
    s = lenswave.build(stack, tmp_path / "rgb.lws")
    assert s.slices == 3 and s.channels == 3
    for k in range(3):
        np.testing.assert_array_equal(s.reconstruct(slice=k), stack[k])


@pytest.mark.parametrize("make_view", [
    lambda a: a[:, ::2],            # strided columns
    lambda a: a.T,                  # Fortran order
    lambda a: a[::-1, 3:-2],        # negative stride, offset
])
def test_non_contiguous_array_is_read_as_its_values(lenswave, tmp_path, make_view):
    view = make_view(smooth_image(60, 90, 0, np.uint8))
    assert not view.flags.c_contiguous
    s = lenswave.build(view, tmp_path / "v.lws")
    np.testing.assert_array_equal(s.reconstruct(), view)
    c = lenswave.build(np.ascontiguousarray(view), tmp_path / "c.lws")
    assert s.levels == c.levels
    np.testing.assert_array_equal(s.reconstruct(s.levels), c.reconstruct(s.levels))


def test_dtypes_of_build(lenswave, tmp_path):
    a = smooth_image(32, 32, 0, np.float32)
    d = lenswave.build(a.astype(np.float64), tmp_path / "d.lws", levels=2)
    f = lenswave.build(a, tmp_path / "f.lws", levels=2)
    assert d.dtype == np.float32  # float64 is stored as float32
    np.testing.assert_array_equal(d.reconstruct(), f.reconstruct())
    h = lenswave.build(a.astype(np.float16), tmp_path / "h.lws", levels=2)
    assert h.dtype == np.float16 and h.reconstruct().dtype == np.float16
    assert np.max(np.abs(h.reconstruct().astype(np.float32) - a.astype(np.float16).astype(np.float32))) <= 0.5
    i = lenswave.build((a * 10).astype(np.int16), tmp_path / "i.lws", levels=2)
    assert i.dtype == np.int16
    np.testing.assert_array_equal(i.reconstruct(), (a * 10).astype(np.int16))


def test_store_properties_and_paths(lenswave, tmp_path):
    import pathlib
    a = smooth_image(50, 70, 4, np.uint8)
    s = lenswave.build(a, pathlib.Path(tmp_path) / "rgba.lws", "haar", 3, axes="yxc", channel_names=["R", "G", "B", "A"])
    assert s.filter == "haar" and s.levels == 3 and s.channels == 4 and s.spacing == (1.0, 1.0, 1.0)
    assert s.shape == (50, 70) and s.padded_shape == (56, 72)
    assert s.reconstruct().shape == (50, 70, 4)
    np.testing.assert_array_equal(s.reconstruct(), a)
    info = run_cli("info", tmp_path / "rgba.lws", "--json").stdout
    assert '"filter": "haar"' in info and '"levels": 3' in info and '"width": 70' in info


def test_threads_share_one_store(lenswave, tmp_path):
    # The GIL is released inside reads: windows read from several Python
    # threads at once equal the same windows read one after another.
    from concurrent.futures import ThreadPoolExecutor
    a = smooth_image(256, 256, 3, np.uint8)
    s = lenswave.build(a, tmp_path / "t.lws", levels=4, axes="yxc")
    spots = [(x, y) for x in range(0, 12, 3) for y in range(0, 12, 4)]
    alone = [s.roi(4, x, y, size=4, levels_up=3) for x, y in spots]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(lambda p: s.roi(4, p[0], p[1], size=4, levels_up=3), spots))
    for one, other in zip(alone, together):
        np.testing.assert_array_equal(one, other)


@pytest.mark.parametrize("shape", [(1000, 3000, 3), (333, 517), (70, 4100, 3)])
def test_reconstruct_of_many_bands_is_every_pixel(lenswave, tmp_path, shape):
    """reconstruct() goes band by band into the array (wide images make many
    bands): every pixel of a random image comes back, at level 0 in its own
    type, and a coarser level equals the store's context crop."""
    rng = np.random.default_rng(sum(shape))
    a = rng.integers(0, 256, size=shape, dtype=np.uint8)
    s = lenswave.build(a, str(tmp_path / "bands.lws"), axes="yxc" if a.ndim == 3 else None)
    back = s.reconstruct()
    assert back.dtype == np.uint8 and back.flags.c_contiguous
    np.testing.assert_array_equal(back, a)
    coarse = s.reconstruct(1)
    np.testing.assert_array_equal(coarse, s.context(1)[:coarse.shape[0], :coarse.shape[1]])


def test_reconstruct_needs_the_array_and_a_few_bands(tmp_path):
    """A 4096x4096 uint8 level (16 MiB) in a child whose address space leaves
    64 MiB above what it holds once the store is open: the array and a few
    bands fit (the whole-level path needed about 24 bytes a sample)."""
    import os
    import subprocess
    import sys
    script = f"""
import resource, numpy as np, lenswave
a = np.add.outer(np.arange(4096), np.arange(4096)).astype(np.uint8)
lenswave.build(a, {str(tmp_path / 'big.lws')!r})
s = lenswave.open({str(tmp_path / 'big.lws')!r})
vm = int(open('/proc/self/statm').read().split()[0]) * resource.getpagesize()
resource.setrlimit(resource.RLIMIT_AS, (vm + (64 << 20), resource.RLIM_INFINITY))
back = s.reconstruct(0)
print(back.shape, bool((back == a).all()))
"""
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=os.environ)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "(4096, 4096) True", p.stdout + p.stderr
