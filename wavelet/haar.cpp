#include "wavelet/haar.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace lw {
namespace {

double step_scale(HaarNorm norm) { return norm == HaarNorm::kNormalized ? 1 / std::sqrt(2.0) : 0.5; }
double unstep_scale(HaarNorm norm) { return norm == HaarNorm::kNormalized ? 1 / std::sqrt(2.0) : 1.0; }

// DecompositionStep on h samples spaced `stride` apart.
void step(double* c, int h, std::ptrdiff_t stride, HaarNorm norm, std::vector<double>& tmp) {
  const double s = step_scale(norm);
  tmp.resize(h);
  for (int i = 0; i < h / 2; ++i) {
    const double a = c[2 * i * stride], b = c[(2 * i + 1) * stride];
    tmp[i] = (a + b) * s;
    tmp[h / 2 + i] = (a - b) * s;
  }
  for (int i = 0; i < h; ++i) c[i * stride] = tmp[i];
}

void unstep(double* c, int h, std::ptrdiff_t stride, HaarNorm norm, std::vector<double>& tmp) {
  const double s = unstep_scale(norm);
  tmp.resize(h);
  for (int i = 0; i < h / 2; ++i) {
    const double a = c[i * stride], d = c[(h / 2 + i) * stride];
    tmp[2 * i] = (a + d) * s;
    tmp[2 * i + 1] = (a - d) * s;
  }
  for (int i = 0; i < h; ++i) c[i * stride] = tmp[i];
}

void decompose_line(double* c, int n, std::ptrdiff_t stride, HaarNorm norm, std::vector<double>& tmp) {
  if (norm == HaarNorm::kNormalized)
    for (int i = 0; i < n; ++i) c[i * stride] /= std::sqrt(static_cast<double>(n));
  for (int h = n; h > 1; h /= 2) step(c, h, stride, norm, tmp);
}

void reconstruct_line(double* c, int n, std::ptrdiff_t stride, HaarNorm norm, std::vector<double>& tmp) {
  for (int h = 2; h <= n; h *= 2) unstep(c, h, stride, norm, tmp);
  if (norm == HaarNorm::kNormalized)
    for (int i = 0; i < n; ++i) c[i * stride] *= std::sqrt(static_cast<double>(n));
}

}  // namespace

void check_haar_length(int n) {
  if (n < 1 || (n & (n - 1)) != 0)
    throw std::invalid_argument("Haar transform: length " + std::to_string(n) + " is not a power of two");
}

void haar_decompose(double* c, int n, HaarNorm norm) {
  check_haar_length(n);
  std::vector<double> tmp;
  decompose_line(c, n, 1, norm, tmp);
}

void haar_reconstruct(double* c, int n, HaarNorm norm) {
  check_haar_length(n);
  std::vector<double> tmp;
  reconstruct_line(c, n, 1, norm, tmp);
}

void haar_standard_decompose(double* c, int w, int h, HaarNorm norm) {
  check_haar_length(w);
  check_haar_length(h);
  std::vector<double> tmp;
  for (int y = 0; y < h; ++y) decompose_line(c + static_cast<std::ptrdiff_t>(y) * w, w, 1, norm, tmp);
  for (int x = 0; x < w; ++x) decompose_line(c + x, h, w, norm, tmp);
}

void haar_standard_reconstruct(double* c, int w, int h, HaarNorm norm) {
  check_haar_length(w);
  check_haar_length(h);
  std::vector<double> tmp;
  for (int x = 0; x < w; ++x) reconstruct_line(c + x, h, w, norm, tmp);
  for (int y = 0; y < h; ++y) reconstruct_line(c + static_cast<std::ptrdiff_t>(y) * w, w, 1, norm, tmp);
}

void haar_nonstandard_decompose(double* c, int n, HaarNorm norm) {
  check_haar_length(n);
  std::vector<double> tmp;
  if (norm == HaarNorm::kNormalized)
    for (long long i = 0; i < static_cast<long long>(n) * n; ++i) c[i] /= n;
  for (int h = n; h > 1; h /= 2) {
    for (int y = 0; y < h; ++y) step(c + static_cast<std::ptrdiff_t>(y) * n, h, 1, norm, tmp);
    for (int x = 0; x < h; ++x) step(c + x, h, n, norm, tmp);
  }
}

void haar_nonstandard_reconstruct(double* c, int n, HaarNorm norm) {
  check_haar_length(n);
  std::vector<double> tmp;
  for (int h = 2; h <= n; h *= 2) {
    for (int x = 0; x < h; ++x) unstep(c + x, h, n, norm, tmp);
    for (int y = 0; y < h; ++y) unstep(c + static_cast<std::ptrdiff_t>(y) * n, h, 1, norm, tmp);
  }
  if (norm == HaarNorm::kNormalized)
    for (long long i = 0; i < static_cast<long long>(n) * n; ++i) c[i] *= n;
}

}  // namespace lw
