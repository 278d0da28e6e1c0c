#pragma once
/// @file
/// Eigen-decomposition of a small symmetric matrix by the cyclic Jacobi method (Golub and Van
/// Loan, Matrix Computations, 4th ed., §8.5). For the 3x3 inertia tensors and the 4x4 contact
/// blocks the library meets, Jacobi is as fast as a tridiagonal QR and more accurate (relative
/// accuracy in every eigenvalue of a well-scaled matrix), and it costs a fraction of the compile
/// time of Eigen::SelfAdjointEigenSolver, whose Householder machinery is instantiated in every
/// translation unit that includes it.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace rigid {

/// The eigen-decomposition of a symmetric N x N matrix: A = vectors diag(values) vectors^T.
template <typename T, int N>
struct SymmetricEigen {
  Eigen::Matrix<T, N, 1> values;   ///< ascending
  Eigen::Matrix<T, N, N> vectors;  ///< column k belongs to values[k]; orthonormal, det +1 or -1
};

/// A must be symmetric (only its upper triangle is read) and finite.
template <typename T, int N>
[[nodiscard]] SymmetricEigen<T, N> symmetric_eigen(const Eigen::Matrix<T, N, N>& A_in) {
  Eigen::Matrix<T, N, N> A = A_in.template selfadjointView<Eigen::Upper>();
  Eigen::Matrix<T, N, N> V = Eigen::Matrix<T, N, N>::Identity();
  const T scale2 = A.squaredNorm();
  const T eps = std::numeric_limits<T>::epsilon();
  // Quadratic convergence: a handful of sweeps reach round-off; the cap only guards NaN input.
  for (int sweep = 0; sweep < 50; ++sweep) {
    T off2 = T(0);
    for (int p = 0; p < N; ++p)
      for (int q = p + 1; q < N; ++q) off2 += A(p, q) * A(p, q);
    if (!(off2 > eps * eps * scale2)) break;
    for (int p = 0; p < N; ++p)
      for (int q = p + 1; q < N; ++q) {
        if (A(p, q) == T(0)) continue;
        // The rotation that zeroes A(p, q): t = tan(angle) is the smaller root of
        // t^2 + 2 theta t - 1 = 0 with theta = (A_qq - A_pp) / (2 A_pq).
        const T theta = (A(q, q) - A(p, p)) / (T(2) * A(p, q));
        const T abs_theta = std::abs(theta);
        const T t_abs = abs_theta > T(1) / eps ? T(0.5) / abs_theta : T(1) / (abs_theta + std::sqrt(abs_theta * abs_theta + T(1)));
        const T t = theta < T(0) ? -t_abs : t_abs;
        const T c = T(1) / std::sqrt(t * t + T(1)), s = t * c;
        for (int k = 0; k < N; ++k) {
          const T akp = A(k, p), akq = A(k, q);
          A(k, p) = c * akp - s * akq;
          A(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < N; ++k) {
          const T apk = A(p, k), aqk = A(q, k);
          A(p, k) = c * apk - s * aqk;
          A(q, k) = s * apk + c * aqk;
        }
        for (int k = 0; k < N; ++k) {
          const T vkp = V(k, p), vkq = V(k, q);
          V(k, p) = c * vkp - s * vkq;
          V(k, q) = s * vkp + c * vkq;
        }
      }
  }
  SymmetricEigen<T, N> out;
  int order[N];
  for (int k = 0; k < N; ++k) order[k] = k;
  std::sort(order, order + N, [&](int a, int b) { return A(a, a) < A(b, b); });
  for (int k = 0; k < N; ++k) {
    out.values[k] = A(order[k], order[k]);
    out.vectors.col(k) = V.col(order[k]);
  }
  return out;
}

}  // namespace rigid
