// SO(3) and quaternion helpers against independent closed forms.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "rigid/math/counting_sort.hpp"
#include "rigid/math/quaternion.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/math/symmetric_eigen.hpp"

using namespace rigid;

TEMPLATE_TEST_CASE("skew(a) b equals a x b and unskew inverts it", "[math]", float, double, long double) {
  using T = TestType;
  const Vec3<T> a(T(0.3), T(-1.2), T(2.5)), b(T(-0.7), T(0.4), T(1.1));
  const T eps = std::numeric_limits<T>::epsilon();
  CHECK((skew(a) * b - a.cross(b)).norm() <= 8 * eps * a.norm() * b.norm());
  CHECK((skew(a) + skew(a).transpose()).norm() == T(0));  // skew-symmetric exactly
  CHECK((unskew(skew(a)) - a).norm() == T(0));
}

TEMPLATE_TEST_CASE("so3_exp is the rotation about the axis by the angle, and so3_log inverts it",
                   "[math]", float, double, long double) {
  using T = TestType;
  const T eps = std::numeric_limits<T>::epsilon();
  // Independent answer: Eigen's AngleAxis for the same axis and angle.
  for (T angle : {T(1e-9), T(1e-4), T(0.5), T(2), T(3.1)}) {
    const Vec3<T> axis = Vec3<T>(T(1), T(-2), T(0.5)).normalized();
    const Mat3<T> expected = Eigen::AngleAxis<T>(angle, axis).toRotationMatrix();
    const Mat3<T> R = so3_exp<T>(angle * axis);
    CHECK((R - expected).norm() <= 16 * eps);
    CHECK(orthonormality_error(R) <= 16 * eps);
    CHECK((so3_log(R) - angle * axis).norm() <= 64 * eps * std::max(T(1), angle));
    CHECK((quat_exp<T>(angle * axis).toRotationMatrix() - expected).norm() <= 16 * eps);
  }
}

TEMPLATE_TEST_CASE("so3_log is accurate near a half turn", "[math]", double, long double) {
  using T = TestType;
  const T eps = std::numeric_limits<T>::epsilon();
  const Vec3<T> axis = Vec3<T>(T(0.2), T(0.9), T(-0.4)).normalized();
  const T angle = std::numbers::pi_v<T> - T(1e-7);
  const Mat3<T> R = Eigen::AngleAxis<T>(angle, axis).toRotationMatrix();
  CHECK((so3_log(R) - angle * axis).norm() <= 64 * eps);
}

TEMPLATE_TEST_CASE("so3_dexp_inv inverts the differential of exp", "[math]", double, long double) {
  using T = TestType;
  // Independent answer: d/ds exp(phi + s u) exp(phi)^T at s = 0 is [dexp_phi u]x; apply
  // dexp_inv to it by central differences in long double and compare.
  const Vec3<T> phi(T(0.4), T(-0.9), T(0.7)), u(T(-0.3), T(0.5), T(0.8));
  const long double s = 1e-6L;
  using L = long double;
  const Vec3<L> phil = phi.template cast<L>(), ul = u.template cast<L>();
  const Mat3<L> D = (so3_exp<L>(phil + s * ul) - so3_exp<L>(phil - s * ul)) / (2 * s) *
                    so3_exp<L>(phil).transpose();
  const Vec3<L> dexp_u = unskew(D);
  const Vec3<T> recovered = so3_dexp_inv<T>(phi, dexp_u.template cast<T>());
  CHECK((recovered - u).norm() <= T(1e-9));
}

TEMPLATE_TEST_CASE("orthonormalize returns the nearest rotation to a perturbed one", "[math]", float,
                   double, long double) {
  using T = TestType;
  const T eps = std::numeric_limits<T>::epsilon();
  const Mat3<T> R = so3_exp<T>(Vec3<T>(T(0.3), T(1.1), T(-0.6)));
  Mat3<T> P;
  P << T(1), T(-2), T(3), T(0.5), T(1), T(-1), T(2), T(0), T(1);
  Mat3<T> A = R + T(1e-3) * P;
  orthonormalize(A);
  CHECK(orthonormality_error(A) <= 16 * eps);
  CHECK(A.determinant() > T(0));
  // Independent answer: the orthogonal polar factor U V^T from Eigen's SVD of R + dP.
  const Eigen::JacobiSVD<Mat3<T>> svd(R + T(1e-3) * P, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Mat3<T> polar = svd.matrixU() * svd.matrixV().transpose();
  CHECK((A - polar).norm() <= 64 * eps);
}

TEMPLATE_TEST_CASE("symmetric_eigen recovers the spectrum and eigenvectors of Q D Q^T", "[math]", float, double,
                   long double) {
  using T = TestType;
  const T eps = std::numeric_limits<T>::epsilon();
  // A 3x3 with known spectrum: D = diag(1, 2.5, 7) rotated by a generic Q (exact rotation from
  // so3_exp); Jacobi's eigenvalues are accurate to a few eps relative to |A| (Golub and Van
  // Loan §8.5.4), the eigenvectors to eps |A| / gap with gaps >= 1.5 here.
  const Mat3<T> Q = so3_exp<T>(Vec3<T>(T(0.4), T(-1.2), T(0.7)));
  const Vec3<T> d(T(7), T(1), T(2.5));
  const Mat3<T> A = Q * d.asDiagonal() * Q.transpose();
  const auto eig = symmetric_eigen<T, 3>(A);
  CHECK(std::abs(eig.values[0] - T(1)) <= 32 * eps * T(7));
  CHECK(std::abs(eig.values[1] - T(2.5)) <= 32 * eps * T(7));
  CHECK(std::abs(eig.values[2] - T(7)) <= 32 * eps * T(7));
  const int column_of[3] = {1, 2, 0};  // Q's column holding each ascending eigenvalue
  for (int k = 0; k < 3; ++k)
    CHECK(std::abs(std::abs(eig.vectors.col(k).dot(Q.col(column_of[k]))) - T(1)) <= 64 * eps * T(7) / T(1.5));
  CHECK((eig.vectors.transpose() * eig.vectors - Mat3<T>::Identity()).norm() <= 32 * eps);

  // A singular 4x4 (rank 3, the shape of a box's four coplanar contact rows): the zero
  // eigenvalue comes out at round-off and V diag(values) V^T rebuilds the matrix.
  using Mat4 = Eigen::Matrix<T, 4, 4>;
  Eigen::Matrix<T, 4, 3> B;
  B << T(1), T(0.5), T(-0.5), T(1), T(-0.5), T(0.5), T(1), T(0.5), T(0.5), T(1), T(-0.5), T(-0.5);
  const Mat4 K = B * B.transpose();
  const auto e4 = symmetric_eigen<T, 4>(K);
  const T scale = K.norm();
  CHECK(std::abs(e4.values[0]) <= 32 * eps * scale);
  CHECK(e4.values[1] > T(0.1));
  CHECK((e4.vectors * e4.values.asDiagonal() * e4.vectors.transpose() - K).norm() <= 32 * eps * scale);

  // Already diagonal with a repeated value: returned as is, sorted.
  const auto ed = symmetric_eigen<T, 3>(Mat3<T>(Vec3<T>(T(3), T(1), T(3)).asDiagonal()));
  CHECK(ed.values == Vec3<T>(T(1), T(3), T(3)));
}

TEMPLATE_TEST_CASE("the Cayley map is the rotation by 2 atan(|a|/2) about a, from either side and as a quaternion",
                   "[math]", float, double, long double) {
  using T = TestType;
  const T eps = std::numeric_limits<T>::epsilon();
  // Independent answer: Eigen's AngleAxis with the Cayley map's angle (Iserles et al. 2000, §8.3).
  const Mat3<T> R = so3_exp<T>(Vec3<T>(T(0.3), T(1.1), T(-0.6)));
  const Quat<T> q(R);
  const Vec3<T> axis = Vec3<T>(T(1), T(-2), T(0.5)).normalized();
  for (T size : {T(1e-6), T(1e-3), T(0.5), T(2), T(30)}) {
    CAPTURE(size);
    const Vec3<T> a = size * axis;
    const Eigen::AngleAxis<T> rotation(T(2) * std::atan(size / T(2)), axis);
    const Mat3<T> C = rotation.toRotationMatrix();
    CHECK((so3_cayley(a) - C).norm() <= 16 * eps);
    CHECK((so3_cayley_left(a, R) - C * R).norm() <= 16 * eps);
    CHECK((so3_cayley_right(R, a) - R * C).norm() <= 16 * eps);
    CHECK(orthonormality_error(so3_cayley_right(R, a)) <= 16 * eps);
    CHECK(quat_cayley(a).angularDistance(Quat<T>(rotation)) <= 16 * eps);
    const Quat<T> moved = quat_times_cayley(q, a);
    CHECK(std::abs(moved.squaredNorm() - T(1)) <= 8 * eps);
    CHECK((moved.toRotationMatrix() - R * C).norm() <= 16 * eps);
  }
}

TEST_CASE("stable_counting_sort gives what std::stable_sort gives on the kept items", "[math]") {
  // 500 items with keys in -1..6 (-1: left out), from a fixed seed; the answer computed the
  // other way: filter, then std::stable_sort by key. Run twice on the same scratch, so stale
  // counts and output must not leak into the second result.
  std::mt19937 random(7);
  std::uniform_int_distribution<int> pick(-1, 6);
  std::vector<int> key_of(500);
  for (int& k : key_of) k = pick(random);
  std::vector<std::uint32_t> expected;
  for (std::uint32_t i = 0; i < key_of.size(); ++i)
    if (key_of[i] >= 0) expected.push_back(i);
  std::stable_sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) { return key_of[a] < key_of[b]; });
  std::vector<std::uint32_t> counts, out{99, 99};
  for (int run = 0; run < 2; ++run) {
    stable_counting_sort(
        key_of.size(), [](std::size_t i) { return static_cast<std::uint32_t>(i); },
        [&](std::uint32_t i) { return key_of[i]; }, counts, out);
    CHECK(out == expected);
  }
  // Nothing kept, and nothing at all: empty.
  stable_counting_sort(key_of.size(), [](std::size_t i) { return static_cast<std::uint32_t>(i); },
                       [](std::uint32_t) { return -1; }, counts, out);
  CHECK(out.empty());
  stable_counting_sort(0, [](std::size_t i) { return static_cast<std::uint32_t>(i); }, [](std::uint32_t) { return 0; },
                       counts, out);
  CHECK(out.empty());
}
