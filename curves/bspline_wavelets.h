// Endpoint-interpolating B-spline scaling functions and wavelets on [0, 1]
// (the primer, part 2, section 3 and Appendix A), degree 0-3. Level j has
// 2^j uniform intervals and m_j = 2^j + d scaling functions; the 2^(j-1)
// wavelets of level j-1 live in V^j.
//
// P^j (m_j x m_(j-1)) comes from B-spline knot insertion (each new midpoint
// knot inserted into the identity); Q^j (m_j x 2^(j-1)) spans the
// orthogonal complement <Phi^(j-1) | Psi^(j-1)> = 0, each column the
// shortest run of consecutive coefficients that (P^j)^T I^j annihilates
// (I^j the Gram matrix of Phi^j, by Gauss-Legendre quadrature, exact), the
// right half the mirror image of the left, each wavelet scaled to unit L2
// norm. The Appendix's printed matrices are partly garbled in our copy;
// these are derived, and tests check the refinement relation, the
// orthogonality and that [P | Q] is invertible.
#pragma once
#include <vector>

namespace lw::curves {

// A sparse matrix stored by columns: column c has values[c] at rows first[c], first[c]+1, ...
struct BandedColumns {
  int rows = 0;
  std::vector<int> first;
  std::vector<std::vector<double>> values;
  int cols() const { return static_cast<int>(first.size()); }
  double at(int r, int c) const;
};

// Knots of level j: d+1 zeros, the interior i / 2^j, d+1 ones.
std::vector<double> level_knots(int degree, int j);
int function_count(int degree, int j);  // m_j = 2^j + d

// The d+1 basis functions of level j that are non-zero at u, into out[0..d];
// returns the index of the first. Constant time.
int basis_span(int degree, int j, double u, double* out);
// The values of the m_j basis functions of level j at u (length m_j).
std::vector<double> basis_values(int degree, int j, double u);
// Where the curve with control points `coeff` (m_j of them, x or y) is at u.
double evaluate(int degree, int j, const std::vector<double>& coeff, double u);

// Gram matrix I^j = [<phi_a, phi_b>] (dense, m_j x m_j; only for tests and Q).
std::vector<std::vector<double>> gram_matrix(int degree, int j);

BandedColumns refinement_matrix(int degree, int j);  // P^j
BandedColumns wavelet_matrix(int degree, int j);     // Q^j
BandedColumns wavelet_matrix(int degree, int j, const BandedColumns& p);  // Q^j from a P^j already at hand

// Decomposition of one level by the banded system [P^j | Q^j] [c; d] = fine
// (columns interleaved by position, band LU with partial pivoting: linear in
// m_j; A^j and B^j are never formed). Several coordinates share one
// factorization. Reconstruction: fine = P c + Q d.
class LevelFilterBank {
 public:
  LevelFilterBank(int degree, int j);
  int fine_count() const { return p_.rows; }
  int coarse_count() const { return p_.cols(); }
  void decompose(const std::vector<double>& fine, std::vector<double>* coarse, std::vector<double>* detail) const;
  void reconstruct(const std::vector<double>& coarse, const std::vector<double>& detail, std::vector<double>* fine) const;
  const BandedColumns& p() const { return p_; }
  const BandedColumns& q() const { return q_; }

 private:
  BandedColumns p_, q_;
  std::vector<int> order_;  // unknown slot -> column of [P | Q]
  int kl_ = 0, ku_ = 0;
  std::vector<double> lu_;  // banded LU, width 2 kl + ku + 1
  std::vector<int> pivot_;
};

}  // namespace lw::curves
