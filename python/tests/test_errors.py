"""Bad arguments: a Python exception, never a crash; for what the command
line also refuses, lenswave.Error with its one-line message."""
import numpy as np
import pytest

from conftest import cli_error, smooth_image, write_tiff


@pytest.fixture
def store(lenswave, tmp_path):
    a = smooth_image(64, 80, 0, np.uint8)
    write_tiff(tmp_path / "in.tif", a)
    lenswave.build(a, tmp_path / "s.lws", levels=3)
    return tmp_path / "s.lws"


def same_message(excinfo, *cli_args):
    assert str(excinfo.value) == cli_error(*cli_args)


def test_error_is_a_runtime_error(lenswave):
    assert issubclass(lenswave.Error, RuntimeError)


def test_missing_file(lenswave, tmp_path):
    with pytest.raises(lenswave.Error) as e:
        lenswave.open(tmp_path / "nothing.lws")
    same_message(e, "info", tmp_path / "nothing.lws")
    assert "nothing.lws" in str(e.value)


def test_not_a_store(lenswave, tmp_path):
    (tmp_path / "text.lws").write_text("hello\n")
    with pytest.raises(lenswave.Error) as e:
        lenswave.open(tmp_path / "text.lws")
    same_message(e, "info", tmp_path / "text.lws")


def test_truncated_store(lenswave, store, tmp_path):
    data = store.read_bytes()
    bad = tmp_path / "cut.lws"
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(lenswave.Error) as e:
        lenswave.open(bad)
    same_message(e, "reconstruct", bad, "-o", tmp_path / "x.tif")


def test_damaged_tile(lenswave, store, tmp_path):
    data = bytearray(store.read_bytes())
    data[40] ^= 0xFF  # inside the first coded tile: its checksum fails when it is read
    bad = tmp_path / "damaged.lws"
    bad.write_bytes(bytes(data))
    s = lenswave.open(bad)  # the index is fine
    with pytest.raises(lenswave.Error) as e:
        s.reconstruct()
    same_message(e, "reconstruct", bad, "-o", tmp_path / "x.tif")
    assert not (tmp_path / "x.tif").exists()


def test_level_window_slice_keep_out_of_range(lenswave, store, tmp_path):
    s = lenswave.open(store)
    out = tmp_path / "x.tif"
    with pytest.raises(lenswave.Error) as e:
        s.reconstruct(9)
    same_message(e, "reconstruct", store, "--level", 9, "-o", out)
    with pytest.raises(lenswave.Error) as e:
        s.reconstruct(slice=2)
    same_message(e, "reconstruct", store, "--slice", 2, "-o", out)
    with pytest.raises(lenswave.Error) as e:
        s.roi(2, 15, 0, size=8, levels_up=1)
    same_message(e, "roi", store, "--context-level", 2, "--at", "15,0", "--size", 8, "--levels", 1, "-o", out)
    with pytest.raises(lenswave.Error) as e:
        s.roi(2, 0, 0, size=8, levels_up=3)
    same_message(e, "roi", store, "--context-level", 2, "--at", "0,0", "--size", 8, "--levels", 3, "-o", out)
    with pytest.raises(lenswave.Error) as e:
        s.roi(2, 0, 0, size=8, keep=0)
    same_message(e, "roi", store, "--context-level", 2, "--at", "0,0", "--size", 8, "--levels", 1, "--keep", 0,
                 "-o", out)
    with pytest.raises(lenswave.Error) as e:
        s.context(4)
    assert "level 4 is outside 0..3" in str(e.value)


def test_build_refusals_match_the_command_line(lenswave, tmp_path):
    a = smooth_image(64, 80, 0, np.uint8)
    write_tiff(tmp_path / "in.tif", a)
    cases = [
        (dict(filter="nope"), ["--filter", "nope"], "s.lws"),
        (dict(levels=9), ["--levels", 9], "s.lws"),
        (dict(transform="integer"), ["--transform", "integer"], "s.exr"),
        (dict(color="rct"), ["--color", "rct"], "s.lws"),
        ({}, [], "s.png"),
    ]
    for kwargs, flags, name in cases:
        with pytest.raises(lenswave.Error) as e:
            lenswave.build([str(tmp_path / "in.tif")], tmp_path / name, **kwargs)
        same_message(e, "build", tmp_path / "in.tif", "-o", tmp_path / name, *flags)
        assert not (tmp_path / name).exists()
        # From an array the same reason, naming the array (or the output) instead of the file.
        with pytest.raises(lenswave.Error) as f:
            lenswave.build(a, tmp_path / name, **kwargs)
        assert str(f.value).split(": ", 1)[1] == str(e.value).split(": ", 1)[1]
        assert not (tmp_path / name).exists()


def test_output_over_input_and_spacing_are_refused(lenswave, tmp_path):
    a = smooth_image(64, 80, 0, np.uint8)
    write_tiff(tmp_path / "in.tif", a)
    before = (tmp_path / "in.tif").read_bytes()
    with pytest.raises(lenswave.Error) as e:
        lenswave.build([str(tmp_path / "in.tif")], tmp_path / "in.tif")
    same_message(e, "build", tmp_path / "in.tif", "-o", tmp_path / "in.tif")
    assert (tmp_path / "in.tif").read_bytes() == before
    for bad in [(float("inf"), 1, 1), (1, float("nan"), 1), (1, 1, 0)]:
        with pytest.raises(ValueError):
            lenswave.build(a, tmp_path / "s.lws", spacing=bad)
    assert not (tmp_path / "s.lws").exists()


def test_missing_input_file(lenswave, tmp_path):
    with pytest.raises(lenswave.Error) as e:
        lenswave.build([str(tmp_path / "absent.png")], tmp_path / "s.lws")
    same_message(e, "build", tmp_path / "absent.png", "-o", tmp_path / "s.lws")


def test_nonfinite_pixels(lenswave, tmp_path):
    a = np.ones((32, 32), np.float32)
    a[3, 5] = np.nan
    with pytest.raises(lenswave.Error) as e:
        lenswave.build(a, tmp_path / "n.lws")
    assert str(e.value).startswith("<array>: pixel 5,3 ")
    assert lenswave.build(a, tmp_path / "n.lws", allow_nonfinite=True).shape == (32, 32)


def test_wrong_shapes_and_types(lenswave, tmp_path):
    with pytest.raises(ValueError, match="axes='zyx'"):
        lenswave.build(np.zeros((4, 32, 32), np.uint8), tmp_path / "a.lws")
    with pytest.raises(ValueError, match="wants a 3D array"):
        lenswave.build(np.zeros((32, 32), np.uint8), tmp_path / "a.lws", axes="yxc")
    with pytest.raises(ValueError):
        lenswave.build(np.zeros((32, 32), np.uint8), tmp_path / "a.lws", axes="xy")
    with pytest.raises(ValueError, match="empty"):
        lenswave.build(np.zeros((0, 32), np.uint8), tmp_path / "a.lws")
    with pytest.raises(ValueError, match="channel names"):
        lenswave.build(np.zeros((32, 32, 3), np.uint8), tmp_path / "a.lws", axes="yxc", channel_names=["Y"])
    with pytest.raises(TypeError, match="int32"):
        lenswave.build(np.zeros((32, 32), np.int32), tmp_path / "a.lws")
    with pytest.raises(TypeError):
        lenswave.build(42, tmp_path / "a.lws")
    with pytest.raises(ValueError):
        lenswave.decompose(np.zeros(64))
    with pytest.raises(ValueError):
        lenswave.decompose(np.zeros((2, 64, 64, 1)))
    with pytest.raises(TypeError):
        lenswave.decompose(np.zeros((64, 64), np.complex64))
    with pytest.raises(TypeError):
        lenswave.decompose(np.zeros((64, 64), bool))
    with pytest.raises(TypeError, match="integer=True"):
        lenswave.decompose(np.zeros((64, 64), np.float32), integer=True)
    with pytest.raises(TypeError, match="float32, float64 or int32"):
        lenswave.reconstruct(np.zeros((64, 64), np.uint8), "haar", 2)
    with pytest.raises(ValueError, match="levels"):
        lenswave.reconstruct(np.zeros((64, 64), np.float32))
    assert not (tmp_path / "a.lws").exists()


def test_transform_refusals(lenswave):
    with pytest.raises(lenswave.Error, match=r"^decompose: unknown filter set 'nope' \(known: haar"):
        lenswave.decompose(np.zeros((64, 64)), "nope", 2)
    with pytest.raises(lenswave.Error, match="^decompose: "):
        lenswave.decompose(np.zeros((60, 64)), "haar", 3)  # 60 is not divisible by 8
    with pytest.raises(lenswave.Error, match="^reconstruct: "):
        lenswave.reconstruct(np.zeros((64, 64), np.float32), "haar", 2, to_level=3)
    with pytest.raises(lenswave.Error, match="^reconstruct: "):
        lenswave.reconstruct(np.zeros((64, 64), np.float32), "haar", 9)


def test_whole_array_beyond_memory_says_what_it_needs(tmp_path):
    """A level too large for the process's memory as one array: a one-line
    MemoryError with what it needs and what to use instead (a coarser
    level, roi(), the command line's banded reconstruct), in a child whose
    address space leaves 64 MiB above what it holds: a float32 level of
    128 MiB (reconstruct() needs the array and a few bands: smaller levels
    fit)."""
    import os
    import subprocess
    import sys
    script = f"""
import resource, numpy as np, lenswave
s = lenswave.build(np.zeros((4096, 8192), np.float32), {str(tmp_path / 'big.lws')!r})
vm = int(open('/proc/self/statm').read().split()[0]) * resource.getpagesize()
resource.setrlimit(resource.RLIMIT_AS, (vm + (64 << 20), resource.RLIM_INFINITY))
try:
    s.reconstruct(0)
    print("NO ERROR")
except MemoryError as e:
    print("MemoryError:", e)
print(s.reconstruct(3).shape)
"""
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=os.environ)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert len(lines) == 2, p.stdout
    assert lines[0].startswith("MemoryError: reconstruct(level=0): the 8192x4096 array needs about "), lines[0]
    assert "MiB" in lines[0] and "roi()" in lines[0] and "lenswave reconstruct" in lines[0], lines[0]
    assert lines[1] == "(512, 1024)", p.stdout


def test_roi_beyond_memory_says_what_it_needs(tmp_path):
    """A window too large for the process's memory as one array: the same
    one-line MemoryError, pointing at the command line's banded roi."""
    import os
    import subprocess
    import sys
    script = f"""
import resource, numpy as np, lenswave
s = lenswave.build(np.zeros((4096, 4096), np.uint8), {str(tmp_path / 'big.lws')!r})
vm = int(open('/proc/self/statm').read().split()[0]) * resource.getpagesize()
resource.setrlimit(resource.RLIMIT_AS, (vm + (64 << 20), resource.RLIM_INFINITY))
for keep in (1.0, 0.5):
    try:
        s.roi(3, 0, 0, size=512, levels_up=3, keep=keep)
        print("NO ERROR")
    except MemoryError as e:
        print("MemoryError:", e)
print(s.roi(3, 0, 0, size=32, levels_up=1).shape)
"""
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=os.environ)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert len(lines) == 3, p.stdout
    for line in lines[:2]:
        assert line.startswith("MemoryError: roi(size=512, levels_up=3): the 4096x4096 array needs about "), line
        assert "MiB" in line and "lenswave roi" in line and "--levels 3" in line, line
    assert "--keep 0.5" in lines[1], lines[1]
    assert lines[2] == "(64, 64)", p.stdout
