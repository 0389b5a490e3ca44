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
    c = lenswave.decompose(b)
    assert (c.filter, c.levels) == ("short-quadratic", 4)
    np.testing.assert_allclose(lenswave.reconstruct(c), b, atol=1e-9)
    # As a plain array, the wrong depth gives another image, not an error.
    assert not np.allclose(lenswave.reconstruct(np.asarray(c), "short-quadratic", 3), b, atol=1e-3)


# Issue 22 item 2: decompose's output knows its filter, levels and kind.

@pytest.mark.parametrize("filter", ["haar", "bior2.2", "d4", "short-cubic"])
@pytest.mark.parametrize("integer", [False, True])
@pytest.mark.parametrize("shape,levels", [((64, 96), 3), ((48, 80, 3), 2), ((128, 32), 1)])
def test_coefficients_reconstruct_with_nothing_repeated(lenswave, filter, integer, shape, levels):
    a = smooth_image(shape[0], shape[1], shape[2] if len(shape) == 3 else 0, np.uint8, seed=levels)
    c = lenswave.decompose(a, filter, levels, integer=integer)
    assert isinstance(c, lenswave.Coefficients) and isinstance(c, np.ndarray)
    assert (c.filter, c.levels, c.kind, c.integer, c.layout) == (
        filter, levels, "integer" if integer else "float", integer, "balanced")
    assert c.dtype == (np.int32 if integer else np.float32) and c.shape == a.shape
    back = lenswave.reconstruct(c)
    if integer:
        np.testing.assert_array_equal(back, a)
    else:
        np.testing.assert_array_equal(np.rint(back).astype(np.uint8), a)
    # The same as passing everything, and as the plain array with everything.
    np.testing.assert_array_equal(lenswave.reconstruct(c, filter, levels), back)
    np.testing.assert_array_equal(lenswave.reconstruct(np.asarray(c), filter, levels), back)
    for k in range(levels + 1):
        np.testing.assert_array_equal(lenswave.reconstruct(c, to_level=k),
                                      lenswave.reconstruct(np.asarray(c), filter, levels, to_level=k))


def test_the_issue_case_is_exact_or_an_error(lenswave):
    # decompose(x, 'haar', 3) then reconstruct(c, levels=3) used
    # short-quadratic and came back 274 off on 8-bit data, silently.
    x = smooth_image(64, 64, 0, np.uint8)
    c = lenswave.decompose(x, "haar", 3)
    np.testing.assert_array_equal(np.rint(lenswave.reconstruct(c, levels=3)).astype(np.uint8), x)
    with pytest.raises(lenswave.Error, match=r"^reconstruct: filter 'short-quadratic' disagrees with the "
                                             r"coefficients' filter 'haar'"):
        lenswave.reconstruct(c, "short-quadratic", 3)
    with pytest.raises(lenswave.Error, match=r"^reconstruct: levels 2 disagrees with the coefficients' 3"):
        lenswave.reconstruct(c, levels=2)
    with pytest.raises(lenswave.Error, match=r"^reconstruct: levels 4 disagrees"):
        lenswave.reconstruct(c, "haar", 4)
    # A plain array must say both: no silent default filter any more.
    with pytest.raises(ValueError, match="filter and levels"):
        lenswave.reconstruct(np.asarray(c), levels=3)
    with pytest.raises(ValueError, match="filter and levels"):
        lenswave.reconstruct(np.asarray(c), "haar")


def test_coefficients_through_numpy_operations(lenswave):
    import pickle
    a = smooth_image(64, 96, 3, np.uint8)
    c = lenswave.decompose(a, "bior2.2", 3)
    fields = ("bior2.2", 3, "float")
    # Same-size results keep the fields: arithmetic, copies, in-place edits,
    # a channel (each channel is its own transform), pickling.
    for same in (c * 0.5, c + c, -c, c.copy(), np.abs(c), c.astype(np.float64), c[..., 1], c[:, :, :2],
                 pickle.loads(pickle.dumps(c))):
        assert isinstance(same, lenswave.Coefficients), type(same)
        assert (same.filter, same.levels, same.kind) == fields
    np.testing.assert_array_equal(lenswave.reconstruct(c * 2), lenswave.reconstruct(c) * 2)
    np.testing.assert_array_equal(lenswave.reconstruct(c[..., 1]),
                                  lenswave.reconstruct(np.ascontiguousarray(np.asarray(c)[..., 1]), "bior2.2", 3))
    t = c.copy()
    t[np.abs(t) < 4] = 0  # thresholding, as compression does
    assert isinstance(t, lenswave.Coefficients) and t.levels == 3
    assert lenswave.reconstruct(t).shape == a.shape
    # Anything else loses the fields: a crop is no longer a transform.
    for other in (c[:8, :12], c[0], c.sum(axis=0), c.reshape(-1), np.asarray(c), c.sum()):
        assert getattr(other, "filter", None) is None and getattr(other, "levels", None) is None, type(other)
    with pytest.raises(ValueError, match="filter and levels"):
        lenswave.reconstruct(c[:32, :48])
    # astype to int32 keeps the fields but is not the integer transform.
    with pytest.raises(lenswave.Error, match="float transform are float32 or float64"):
        lenswave.reconstruct(c.astype(np.int32))
    ci = lenswave.decompose(a, "haar", 2, integer=True)
    with pytest.raises(lenswave.Error, match="integer transform are int32"):
        lenswave.reconstruct(ci.astype(np.float32))
    assert "filter='bior2.2', levels=3, kind='float'" in repr(c)
