"""lenswave.decompose / lenswave.reconstruct in memory: balanced (the same
size as the input), inverse of each other, the same samples as a store."""
import numpy as np
import pytest

from conftest import run_cli, smooth_image

FILTERS = ["haar", "linear", "short-quadratic", "short-cubic", "cubic-inverse-powers", "optimal-cubic",
           "bior2.2", "bior3.1", "bior3.3", "rbior2.2", "rbior3.1", "d4"]


def test_sweeps_cover_every_filter_set():
    # FILTERS parametrizes the sweeps below; it must be the library's whole
    # list (whose names tests/wavelet/filter_set_test.cpp checks), as the
    # command lists it: first word of each line after the heading.
    out = run_cli("filters").stdout.splitlines()
    assert sorted(line.split()[0] for line in out[1:] if line.strip()) == sorted(FILTERS)


@pytest.mark.parametrize("filter", FILTERS)
@pytest.mark.parametrize("shape,levels", [((64, 96), 3), ((128, 64), 4), ((48, 80, 3), 2)])
def test_round_trip_float64(lenswave, filter, shape, levels):
    a = smooth_image(shape[0], shape[1], shape[2] if len(shape) == 3 else 0, np.float64)
    c = lenswave.decompose(a, filter, levels)
    assert c.shape == a.shape and c.dtype == np.float64 and c.flags.c_contiguous
    assert not np.array_equal(c, a)
    back = lenswave.reconstruct(c, filter, levels)
    assert back.shape == a.shape and back.dtype == np.float64
    np.testing.assert_allclose(back, a, rtol=0, atol=1e-9 * np.max(np.abs(a)))


@pytest.mark.parametrize("filter", ["haar", "short-quadratic", "bior2.2", "d4"])
def test_round_trip_float32_and_input_dtypes(lenswave, filter):
    a8 = smooth_image(64, 64, 0, np.uint8)
    for a in (a8, a8.astype(np.uint16) * 200, a8.astype(np.int16) - 100, a8.astype(np.float32)):
        c = lenswave.decompose(a, filter, 3)
        assert c.dtype == np.float32 and c.shape == a.shape
        back = lenswave.reconstruct(c, filter, 3)
        # The float transform in float32: integers come back after rounding.
        np.testing.assert_array_equal(np.rint(back).astype(a.dtype), a)


def test_channels_are_transformed_each_on_its_own(lenswave):
    a = smooth_image(32, 48, 3, np.float64)
    c = lenswave.decompose(a, "bior2.2", 2)
    for k in range(3):
        np.testing.assert_array_equal(c[..., k], lenswave.decompose(np.ascontiguousarray(a[..., k]), "bior2.2", 2))


def test_non_contiguous_input(lenswave):
    big = smooth_image(128, 160, 0, np.float64)
    for view in (big[::2, ::2], big.T, big[::-1, 16:-16]):
        assert not view.flags.c_contiguous
        np.testing.assert_array_equal(lenswave.decompose(view, "linear", 2),
                                      lenswave.decompose(np.ascontiguousarray(view), "linear", 2))


def test_layout_coarse_image_is_the_level_approximation(lenswave):
    # Figure 1: after L levels the top-left (H >> L) x (W >> L) is the coarse
    # image, and reconstructing to level k gives decompose's level-k coarse image.
    a = smooth_image(128, 96, 0, np.uint8)
    c = lenswave.decompose(a, "bior2.2", 4, integer=True)
    assert c.dtype == np.int32
    np.testing.assert_array_equal(lenswave.reconstruct(c, "bior2.2", 4), a)
    for k in range(5):
        part = lenswave.reconstruct(c, "bior2.2", 4, to_level=k)
        assert part.shape == (128 >> k, 96 >> k)
        np.testing.assert_array_equal(part, lenswave.decompose(a, "bior2.2", k, integer=True)[:128 >> k, :96 >> k]
                                      if k else a)


def test_integer_transform_equals_the_stores(lenswave, tmp_path):
    # A gray 8-bit .lws holds the same integer transform: its level-L context
    # is decompose(integer=True)'s coarse image, exactly.
    a = smooth_image(128, 160, 0, np.uint8)
    s = lenswave.build(a, tmp_path / "s.lws", "bior2.2", 3)
    c = lenswave.decompose(a, "bior2.2", 3, integer=True)
    np.testing.assert_array_equal(s.context(3), c[:16, :20].astype(np.float32))
    np.testing.assert_array_equal(s.reconstruct(2), lenswave.reconstruct(c, "bior2.2", 3, to_level=2))


def test_float_transform_equals_the_openexr_stores(lenswave, tmp_path):
    a = smooth_image(64, 128, 0, np.float32)
    s = lenswave.build(a, tmp_path / "s.exr", "short-quadratic", 3)
    c = lenswave.decompose(a, "short-quadratic", 3)
    # The same float32 kernels on both paths: bit-identical, not close.
    np.testing.assert_array_equal(s.context(3), c[:8, :16])
    np.testing.assert_array_equal(s.reconstruct(1), lenswave.reconstruct(c, "short-quadratic", 3, to_level=1))


def test_default_levels(lenswave):
    a = np.zeros((256, 512), np.float32)
    c = lenswave.decompose(a)  # short-quadratic, as deep as keeps the short side >= 16
    assert c.shape == a.shape
    b = smooth_image(256, 512, 0, np.float64)
    np.testing.assert_allclose(lenswave.reconstruct(lenswave.decompose(b), "short-quadratic", 4), b, atol=1e-9)
    assert not np.allclose(lenswave.reconstruct(lenswave.decompose(b), "short-quadratic", 3), b, atol=1e-3)
