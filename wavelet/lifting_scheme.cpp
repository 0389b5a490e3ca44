// Derivation of lifting factorizations. The polyphase matrix
//   [c]   [A0 A1] [y0]
//   [d] = [B0 B1] [y1]
// is reduced by right-multiplying with inverse lifting steps (the Euclidean
// algorithm on its first row) until the first row is (1, 0); what is left is
// one last step and diag(1, detail gain). Every choice of remainder and
// both phases are searched; the factorization with the fewest taps wins.
#include "wavelet/lifting_scheme.h"

#include <cmath>
#include <cstdio>
#include <functional>

#include "wavelet/error.h"
#include "wavelet/laurent.h"

namespace lw {
namespace {

constexpr double kTol = 1e-9;
constexpr int kMaxSteps = 10;

struct Matrix {
  Laurent m[2][2];
};

// One reduction, as the lifting step it stands for.
struct Op {
  int target;  // 1: col0 -= col1 * q  <=>  y1 += q y0;  0: col1 -= col0 * q  <=>  y0 += q y1
  Laurent q;
};

void apply(Matrix& r, const Op& op) {
  if (op.target == 1) {
    for (int row = 0; row < 2; ++row) r.m[row][0] = r.m[row][0] - r.m[row][1] * op.q;
  } else {
    for (int row = 0; row < 2; ++row) r.m[row][1] = r.m[row][1] - r.m[row][0] * op.q;
  }
}

bool is_monomial(const Laurent& p) { return p.c.size() == 1 && std::fabs(p.c[0]) > kTol; }
Laurent inverse_monomial(const Laurent& p) { return monomial(1.0 / p.c[0], -p.lo); }

// Solves the small dense system x = A^-1 b by Gaussian elimination with
// partial pivoting; false when singular.
bool solve(std::vector<std::vector<double>> a, std::vector<double> b, std::vector<double>* x) {
  const int n = static_cast<int>(b.size());
  for (int col = 0; col < n; ++col) {
    int piv = col;
    for (int r = col + 1; r < n; ++r)
      if (std::fabs(a[r][col]) > std::fabs(a[piv][col])) piv = r;
    if (std::fabs(a[piv][col]) < 1e-12) return false;
    std::swap(a[piv], a[col]);
    std::swap(b[piv], b[col]);
    for (int r = 0; r < n; ++r) {
      if (r == col) continue;
      const double f = a[r][col] / a[col][col];
      for (int c = col; c < n; ++c) a[r][c] -= f * a[col][c];
      b[r] -= f * b[col];
    }
  }
  x->resize(n);
  for (int i = 0; i < n; ++i) (*x)[i] = b[i] / a[i][i];
  return true;
}

// Every quotient q (span(a) - span(b) + 1 taps) that leaves a remainder
// a - b q shorter than b: the k leftmost and the rest rightmost
// coefficients of a are cancelled, for each k.
std::vector<Laurent> quotients(const Laurent& a, const Laurent& b) {
  std::vector<Laurent> out;
  const int n = a.span(), m = b.span();
  if (n < m || b.zero()) return out;
  const int u = n - m + 1;
  const int qlo = a.lo - b.lo;
  for (int k = 0; k <= u; ++k) {
    if (m == 0 && k > 0) break;  // b a monomial: every choice cancels all of a
    std::vector<int> pos;
    for (int i = 0; i < k; ++i) pos.push_back(a.lo + i);
    for (int i = 0; i < u - k; ++i) pos.push_back(a.hi() - i);
    std::vector<std::vector<double>> mat(u, std::vector<double>(u, 0.0));
    std::vector<double> rhs(u);
    for (int r = 0; r < u; ++r) {
      rhs[r] = a.at(pos[r]);
      for (int j = 0; j < u; ++j) mat[r][j] = b.at(pos[r] - (qlo + j));
    }
    std::vector<double> x;
    if (!solve(mat, rhs, &x)) continue;
    Laurent q{qlo, x};
    q.trim();
    Laurent rem = a - b * q;
    if (!rem.zero() && rem.span() >= m) continue;
    out.push_back(q);
  }
  return out;
}

struct Candidate {
  std::vector<Op> ops;
  Laurent detail;  // the monomial left for the detail channel
  double score = 1e300;
};

double score_of(const std::vector<Op>& ops) {
  double s = 0;
  for (const Op& op : ops) {
    s += static_cast<double>(op.q.c.size()) + 0.5;  // taps, and a little per step
    for (double w : op.q.c) s += 0.01 * std::fabs(w);  // prefer small weights: less rounding gain
  }
  return s;
}

// Completes a reduction whose first row has a zero: steers the coarse gain
// to exactly 1 and cancels the lower-left entry.
bool finish(Matrix r, std::vector<Op> ops, Candidate* out) {
  Laurent& r00 = r.m[0][0];
  Laurent& r01 = r.m[0][1];
  if (r00.zero()) {  // (0, g): two steps make it (1, 0)
    if (!is_monomial(r01)) return false;
    const Laurent g = r01;
    ops.push_back({1, scaled(inverse_monomial(g), -1.0)});
    apply(r, ops.back());
    ops.push_back({0, g});
    apply(r, ops.back());
  } else {
    if (!r01.zero() || !is_monomial(r00)) return false;
    if (!(r00.lo == 0 && std::fabs(r00.c[0] - 1.0) < kTol)) {  // (g, 0), g != 1: three steps
      const Laurent g = r00;
      ops.push_back({0, monomial(1.0, 0) - inverse_monomial(g)});
      apply(r, ops.back());
      ops.push_back({1, monomial(-1.0, 0)});
      apply(r, ops.back());
      ops.push_back({0, monomial(1.0, 0) - g});
      apply(r, ops.back());
    }
  }
  if (!(r.m[0][0].lo == 0 && r.m[0][0].c.size() == 1 && std::fabs(r.m[0][0].c[0] - 1) < kTol && r.m[0][1].zero()))
    return false;
  if (!is_monomial(r.m[1][1])) return false;
  if (!r.m[1][0].zero()) {
    ops.push_back({1, r.m[1][0] * inverse_monomial(r.m[1][1])});
    apply(r, ops.back());
  }
  if (!r.m[1][0].zero()) return false;
  const double s = score_of(ops);
  if (s < out->score) {
    out->ops = ops;
    out->detail = r.m[1][1];
    out->score = s;
  }
  return true;
}

void search(const Matrix& r, const std::vector<Op>& ops, Candidate* best) {
  const Laurent& a0 = r.m[0][0];
  const Laurent& a1 = r.m[0][1];
  if (a0.zero() || a1.zero()) {
    finish(r, ops, best);
    return;
  }
  if (static_cast<int>(ops.size()) >= kMaxSteps) return;
  const auto branch = [&](int target, const Laurent& q) {
    Matrix next = r;
    const Op op{target, q};
    apply(next, op);
    std::vector<Op> more = ops;
    more.push_back(op);
    search(next, more, best);
  };
  if (a0.span() >= a1.span())
    for (const Laurent& q : quotients(a0, a1)) branch(1, q);
  if (a1.span() >= a0.span())
    for (const Laurent& q : quotients(a1, a0)) branch(0, q);
}

// The polyphase matrix of `f` at `s`'s alignment, channel y0 at `phase`.
Matrix polyphase(const FilterSet& f, const LineScheme& s, int phase) {
  Matrix m;
  const auto fill = [&](const std::vector<double>& h, int origin, Laurent* ch0, Laurent* ch1) {
    Laurent p0, p1;
    for (size_t k = 0; k < h.size(); ++k) {
      const int pos = origin + static_cast<int>(k);  // f[2i + pos]
      const int rel = pos - phase;
      if (rel % 2 == 0) p0 = p0 + monomial(h[k], rel / 2);  // both even: exact halves
      else p1 = p1 + monomial(h[k], (pos - (1 - phase)) / 2);
    }
    *ch0 = p0;
    *ch1 = p1;
  };
  fill(f.a, s.a_origin, &m.m[0][0], &m.m[0][1]);
  fill(f.b, s.b_origin, &m.m[1][0], &m.m[1][1]);
  return m;
}

}  // namespace

int LiftingScheme::total_taps() const {
  int n = 0;
  for (const LiftingStep& st : steps) n += static_cast<int>(st.taps.size());
  return n;
}

int mirror_index(int j, int n, Extension left, Extension right) {
  if (n <= 1) return 0;
  for (int iter = 0; iter < 64; ++iter) {
    if (j < 0) j = (left == Extension::kWholeSymmetric) ? -j : -1 - j;
    else if (j >= n) j = (right == Extension::kWholeSymmetric) ? 2 * n - 2 - j : 2 * n - 1 - j;
    else return j;
  }
  return j < 0 ? 0 : n - 1;  // unreachable for the few-sample reaches of real steps
}

LiftingScheme derive_lifting(const FilterSet& f, const LineScheme& s) {
  Candidate best;
  int best_phase = -1;
  for (int phase = 0; phase < 2; ++phase) {
    Candidate c;
    search(polyphase(f, s, phase), {}, &c);
    if (c.score < best.score) {
      best = c;
      best_phase = phase;
    }
  }
  if (best_phase < 0)
    throw WaveletError("filter " + f.name, "its polyphase matrix has no lifting factorization");
  LiftingScheme out;
  out.phase = best_phase;
  // Consecutive steps on the same channel read the same unchanged other
  // channel: one step of their summed filters, rounded once.
  std::vector<Op> merged;
  for (const Op& op : best.ops) {
    if (!merged.empty() && merged.back().target == op.target) merged.back().q = merged.back().q + op.q;
    else merged.push_back(op);
  }
  for (const Op& op : merged) {
    LiftingStep st;
    st.target = op.target;
    for (size_t k = 0; k < op.q.c.size(); ++k)
      if (std::fabs(op.q.c[k]) > 1e-14) st.taps.push_back({op.q.lo + static_cast<int>(k), op.q.c[k]});
    if (!st.taps.empty()) out.steps.push_back(st);
  }
  out.detail_gain = best.detail.c[0];
  out.detail_shift = best.detail.lo;
  // The mirror each channel inherits from the symmetric extension of f:
  // whole-sample on the channel holding the end sample, half-sample on the
  // other (a half-sample extension of f mixes the channels: mirror both HS).
  const bool whole = s.fine_ext == Extension::kWholeSymmetric;
  const int left_channel = out.phase == 0 ? 0 : 1;  // holds f[0]
  const int right_channel = 1 - left_channel;        // holds f[2n-1]
  for (int ch = 0; ch < 2; ++ch) {
    out.ends[ch][0] = (whole && ch == left_channel) ? Extension::kWholeSymmetric : Extension::kHalfSymmetric;
    out.ends[ch][1] = (whole && ch == right_channel) ? Extension::kWholeSymmetric : Extension::kHalfSymmetric;
  }
  return out;
}

std::string describe(const LiftingScheme& s) {
  std::string out = "phase " + std::to_string(s.phase) + ":";
  char buf[64];
  for (const LiftingStep& st : s.steps) {
    out += st.target == 1 ? " d +=" : " c +=";
    for (size_t k = 0; k < st.taps.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%s%.6g@%+d", k ? " " : " ", st.taps[k].weight, st.taps[k].offset);
      out += buf;
    }
    out += ";";
  }
  std::snprintf(buf, sizeof buf, " detail gain %.6g shift %d", s.detail_gain, s.detail_shift);
  return out + buf;
}

}  // namespace lw
