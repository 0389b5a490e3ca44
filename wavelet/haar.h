// Haar transforms as in the primer (Stollnitz, DeRose, Salesin part 1,
// section 2-3): 1D, and the standard and nonstandard 2D decompositions, in
// place, with the primer's normalization (orthonormal basis on [0,1]:
// coefficients times 2^(-j/2)) or with plain averages and half-differences
// ([9 7 3 5] -> [6 2 1 -1]). Lengths must be powers of two.
#pragma once
#include <vector>

namespace lw {

enum class HaarNorm {
  kNormalized,  // the primer's Decomposition: C / sqrt(h), steps divide by sqrt(2)
  kAverages,    // averages and half-differences (the primer's first example)
};

// 1D: the whole pyramid, coarse average first, then details coarse to fine.
void haar_decompose(double* c, int n, HaarNorm norm = HaarNorm::kNormalized);
void haar_reconstruct(double* c, int n, HaarNorm norm = HaarNorm::kNormalized);

// Standard 2D: every row fully, then every column fully (w x h, row-major).
void haar_standard_decompose(double* c, int w, int h, HaarNorm norm = HaarNorm::kNormalized);
void haar_standard_reconstruct(double* c, int w, int h, HaarNorm norm = HaarNorm::kNormalized);

// Nonstandard 2D: one step on rows, one on columns, then the quarter that
// holds the averages, down to one coefficient (n x n).
void haar_nonstandard_decompose(double* c, int n, HaarNorm norm = HaarNorm::kNormalized);
void haar_nonstandard_reconstruct(double* c, int n, HaarNorm norm = HaarNorm::kNormalized);

// Throws std::invalid_argument unless n is a power of two >= 1.
void check_haar_length(int n);

}  // namespace lw
