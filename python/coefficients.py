"""lenswave.Coefficients: what decompose returns, an ndarray that knows the
transform it holds, so reconstruct(c) needs nothing repeated.

  filter   the filter set's name ("haar", "short-quadratic", ...)
  levels   the decomposition levels L
  kind     "float" (float32/float64 coefficients) or "integer" (int32, the
           reversible integer transform); .integer says the same as a bool
  layout   "balanced" (Figure 1, wavelet/plane.h): the only layout
           decompose makes

Numpy operations: the fields follow every result whose first two axes
(H, W) are the transform's: elementwise arithmetic (c * 0.5), copies,
astype, in-place edits (c[abs(c) < t] = 0) and channel selection c[..., k]
(each channel is its own transform). Any other result (a crop c[:16, :20],
a reduction, a reshape) is a plain ndarray, as it no longer holds a whole
transform. Pickling keeps the fields.

transform_binding.cpp executes this file in the module's namespace (the
module stays one extension file; python/CMakeLists.txt embeds it).
"""
import numpy as _np


class Coefficients(_np.ndarray):
    """decompose's output: the coefficients in the input's shape plus the
    filter, levels and kind that reconstruct needs (see help(lenswave))."""

    def __new__(cls, array, filter, levels, kind):
        if kind not in ("float", "integer"):
            raise ValueError(f"Coefficients: kind is 'float' or 'integer', got {kind!r}")
        c = _np.asarray(array).view(cls)
        c.filter, c.levels, c.kind = str(filter), int(levels), kind
        return c

    @staticmethod
    def _same_transform(a, b):
        return a.ndim >= 2 and b.ndim >= 2 and a.shape[:2] == b.shape[:2]

    def _take_fields(self, src):
        keep = isinstance(src, Coefficients) and src.filter is not None and Coefficients._same_transform(self, src)
        self.filter = src.filter if keep else None
        self.levels = src.levels if keep else None
        self.kind = src.kind if keep else None

    def __array_finalize__(self, obj):
        # Views, slices, copies and astype come through here.
        self._take_fields(obj)

    def __array_wrap__(self, out, context=None, *args):
        # Ufunc results: the fields of the operand, where the shape allows.
        out = super().__array_wrap__(out, context, *args)
        if isinstance(out, Coefficients):
            out._take_fields(self)
        return out

    @property
    def integer(self):
        return None if self.kind is None else self.kind == "integer"

    @property
    def layout(self):
        return None if self.kind is None else "balanced"

    def __reduce__(self):
        rebuild, args, state = super().__reduce__()
        return rebuild, args, (state, self.filter, self.levels, self.kind)

    def __setstate__(self, state):
        base, self.filter, self.levels, self.kind = state
        super().__setstate__(base)

    def __repr__(self):
        if self.filter is None:
            return repr(self.view(_np.ndarray))
        return (f"Coefficients(filter={self.filter!r}, levels={self.levels}, kind={self.kind!r},\n"
                f"{self.view(_np.ndarray)!r})")
