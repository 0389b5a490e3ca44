// Small dense matrices for deriving schemes (sizes of a few dozen): not for images.
#pragma once
#include <cstddef>
#include <vector>

namespace lw {

struct DenseMatrix {
  int rows = 0, cols = 0;
  std::vector<double> v;  // row-major, rows x cols
  DenseMatrix() = default;
  DenseMatrix(int r, int c) : rows(r), cols(c), v(static_cast<std::size_t>(r) * c, 0.0) {}
  double& operator()(int r, int c) { return v[static_cast<std::size_t>(r) * cols + c]; }
  double operator()(int r, int c) const { return v[static_cast<std::size_t>(r) * cols + c]; }
};

DenseMatrix multiply(const DenseMatrix& x, const DenseMatrix& y);
// Inverse by Gauss-Jordan with partial pivoting; `ok` false when singular.
DenseMatrix inverse(const DenseMatrix& m, bool* ok);
// max |x - identity|
double distance_to_identity(const DenseMatrix& x);

}  // namespace lw
