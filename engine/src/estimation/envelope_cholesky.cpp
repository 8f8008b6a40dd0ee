#include "estimation/envelope_cholesky.hpp"

#include <algorithm>
#include <cmath>

namespace kestrel {

namespace {

constexpr int B = BlockEnvelopeMatrix::kBlock;

/// s[r][c] -= sum_k a_r[k] b_c[k], k < len: a 3 x len by len x 3 product of
/// panel rows (a_r = a + r * sa, b_c = b + c * sb), nine independent sums.
void SubtractRowProducts(const double* a, int sa, const double* b, int sb, int len, double s[3][3]) {
  const double *a0 = a, *a1 = a + sa, *a2 = a + 2 * sa;
  const double *b0 = b, *b1 = b + sb, *b2 = b + 2 * sb;
  double s00 = 0, s01 = 0, s02 = 0, s10 = 0, s11 = 0, s12 = 0, s20 = 0, s21 = 0, s22 = 0;
  for (int k = 0; k < len; ++k) {
    const double x0 = a0[k], x1 = a1[k], x2 = a2[k];
    const double y0 = b0[k], y1 = b1[k], y2 = b2[k];
    s00 += x0 * y0, s01 += x0 * y1, s02 += x0 * y2;
    s10 += x1 * y0, s11 += x1 * y1, s12 += x1 * y2;
    s20 += x2 * y0, s21 += x2 * y1, s22 += x2 * y2;
  }
  s[0][0] -= s00, s[0][1] -= s01, s[0][2] -= s02;
  s[1][0] -= s10, s[1][1] -= s11, s[1][2] -= s12;
  s[2][0] -= s20, s[2][1] -= s21, s[2][2] -= s22;
}

bool Pivot(double d) { return d != 0 && std::isfinite(d); }

}  // namespace

void BlockEnvelopeMatrix::Reset(const std::vector<int>& first) {
  first_ = first;
  start_.resize(first_.size());
  std::size_t offset = 0;
  for (int I = 0; I < blocks(); ++I) {
    start_[I] = offset;
    offset += static_cast<std::size_t>(B * stride(I));
  }
  values_.assign(offset, 0.0);
}

void BlockEnvelopeMatrix::SetZero() { std::fill(values_.begin(), values_.end(), 0.0); }

void BlockEnvelopeMatrix::CopyValues(const BlockEnvelopeMatrix& other) {
  if (first_ != other.first_) {
    first_ = other.first_;
    start_ = other.start_;
  }
  values_ = other.values_;
}

void BlockEnvelopeMatrix::MultiplySymmetric(const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  y->setZero(size());
  double* out = y->data();
  const double* in = x.data();
  for (int I = 0; I < blocks(); ++I) {
    const int s = stride(I), c0 = B * first_[I];
    for (int r = 0; r < B; ++r) {
      const int i = B * I + r;
      const double* p = panel(I) + r * s - c0;  // indexed by column
      double sum = p[i] * in[i];
      for (int c = c0; c < i; ++c) {
        sum += p[c] * in[c];
        out[c] += p[c] * in[i];
      }
      out[i] += sum;
    }
  }
}

bool BlockEnvelopeMatrix::FactorizeLdlt() {
  // Block row by block row ("bordering"). While block row I is computed it
  // holds W_IJ = L_IJ D_J, so that each block is one product of panel rows
  // with the finished block row J: W_IJ L_JJ^T = A_IJ - sum_K W_IK L_JK^T.
  // Then L_IJ = W_IJ D_J^-1, and the diagonal block
  // A_II - sum_J W_IJ L_IJ^T is factorised as a 3 x 3 LDL^T.
  for (int I = 0; I < blocks(); ++I) {
    const int FI = first_[I], sI = stride(I);
    double* PI = panel(I);
    for (int J = FI; J < I; ++J) {
      const int FJ = first_[J], sJ = stride(J);
      const double* PJ = panel(J);
      const int k0 = std::max(FI, FJ);
      double* WIJ = PI + B * (J - FI);
      double s[3][3];
      for (int r = 0; r < B; ++r)
        for (int c = 0; c < B; ++c) s[r][c] = WIJ[r * sI + c];
      if (J > k0) SubtractRowProducts(PI + B * (k0 - FI), sI, PJ + B * (k0 - FJ), sJ, B * (J - k0), s);
      // X L_JJ^T = S, L_JJ unit lower.
      const double* LJJ = PJ + B * (J - FJ);
      const double l10 = LJJ[sJ], l20 = LJJ[2 * sJ], l21 = LJJ[2 * sJ + 1];
      for (int r = 0; r < B; ++r) {
        const double x0 = s[r][0];
        const double x1 = s[r][1] - x0 * l10;
        const double x2 = s[r][2] - x0 * l20 - x1 * l21;
        WIJ[r * sI] = x0, WIJ[r * sI + 1] = x1, WIJ[r * sI + 2] = x2;
      }
    }
    double* AII = PI + B * (I - FI);
    double d[3][3];
    for (int r = 0; r < B; ++r)
      for (int c = 0; c <= r; ++c) d[r][c] = AII[r * sI + c];
    for (int J = FI; J < I; ++J) {
      const double* PJ = panel(J);
      const int sJ = stride(J);
      const double* DJ = PJ + B * (J - first_[J]);
      const double dj[3] = {DJ[0], DJ[sJ + 1], DJ[2 * sJ + 2]};
      double* WIJ = PI + B * (J - FI);
      double w[3][3];
      for (int r = 0; r < B; ++r)
        for (int c = 0; c < B; ++c) {
          w[r][c] = WIJ[r * sI + c];
          WIJ[r * sI + c] = w[r][c] / dj[c];  // L_IJ
        }
      for (int r = 0; r < B; ++r)
        for (int q = 0; q <= r; ++q)
          for (int c = 0; c < B; ++c) d[r][q] -= w[r][c] * WIJ[q * sI + c];
    }
    const double d0 = d[0][0];
    if (!Pivot(d0)) return false;
    const double l10 = d[1][0] / d0, l20 = d[2][0] / d0;
    const double d1 = d[1][1] - l10 * l10 * d0;
    if (!Pivot(d1)) return false;
    const double l21 = (d[2][1] - l20 * l10 * d0) / d1;
    const double d2 = d[2][2] - l20 * l20 * d0 - l21 * l21 * d1;
    if (!Pivot(d2)) return false;
    AII[0] = d0;
    AII[sI] = l10, AII[sI + 1] = d1;
    AII[2 * sI] = l20, AII[2 * sI + 1] = l21, AII[2 * sI + 2] = d2;
  }
  return true;
}

void BlockEnvelopeMatrix::SolveLdlt(Eigen::VectorXd* b) const {
  double* x = b->data();
  const int n = size();
  for (int i = 0; i < n; ++i) {  // L y = b
    const int I = i / B, c0 = B * first_[I];
    const double* p = panel(I) + (i % B) * stride(I) - c0;
    double s = x[i];
    for (int c = c0; c < i; ++c) s -= p[c] * x[c];
    x[i] = s;
  }
  for (int i = 0; i < n; ++i) x[i] /= diagonal(i);  // D z = y
  for (int i = n - 1; i >= 0; --i) {                // L^T x = z
    const int I = i / B, c0 = B * first_[I];
    const double* p = panel(I) + (i % B) * stride(I) - c0;
    const double xi = x[i];
    for (int c = c0; c < i; ++c) x[c] -= p[c] * xi;
  }
}

}  // namespace kestrel
