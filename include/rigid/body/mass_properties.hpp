#pragma once
/// @file
/// Mass and inertia about the centre of mass in the body frame, validated on construction,
/// and the closed forms for the primitive solids.

#include <cmath>
#include <numbers>

#include "rigid/error.hpp"
#include "rigid/math/symmetric_eigen.hpp"
#include "rigid/math/types.hpp"

namespace rigid {

/// The mass (kg) and the inertia tensor I0 = I_body about the centre of mass in body axes
/// (kg m^2) of one rigid body, validated on construction.
template <Scalar T>
class MassProperties {
 public:
  /// Throws InvalidArgument unless mass is finite and > 0 and I_body is finite, symmetric
  /// (to a few ulps of its largest entry) and positive definite with principal moments
  /// obeying the triangle inequality I1 + I2 >= I3 (equality allowed, to within a few ulps of
  /// double however the moments are stored: a thin plate, see triangle_tolerance()).
  /// A round-off asymmetry within that tolerance is averaged out.
  MassProperties(T mass, const Mat3<T>& I_body) {
    validate(mass, I_body);
    mass_ = mass;
    inv_mass_ = T(1) / mass;
    I_body_ = T(0.5) * (I_body + I_body.transpose());
    I_body_inv_ = I_body_.inverse();
    const Mat3<T> off_diagonal = I_body_ - Mat3<T>(I_body_.diagonal().asDiagonal());
    const T scale = I_body_.diagonal().maxCoeff();
    principal_ = off_diagonal.cwiseAbs().maxCoeff() == T(0);
    isotropic_ = off_diagonal.cwiseAbs().maxCoeff() <= tolerance() * scale &&
                 (I_body_.diagonal().array() - I_body_(0, 0)).abs().maxCoeff() <= tolerance() * scale;
    I_body_inv_diagonal_ = I_body_inv_.diagonal();
  }

  /// A body whose axes are principal: I_body = diag(moments) (kg m^2).
  static MassProperties from_principal(T mass, const Vec3<T>& moments) {
    return MassProperties(mass, Mat3<T>(moments.asDiagonal()));
  }

  /// Solid primitives, centred on the centre of mass, axes along the body axes.
  static MassProperties solid_sphere(T mass, T radius) {
    require_positive(radius, "sphere radius");
    const T I = T(2) / T(5) * mass * radius * radius;
    return from_principal(mass, Vec3<T>::Constant(I));
  }

  /// sides: full edge lengths along body x, y, z.
  static MassProperties solid_box(T mass, const Vec3<T>& sides) {
    for (int k = 0; k < 3; ++k) require_positive(sides[k], "box side length");
    const Vec3<T> s2 = sides.cwiseProduct(sides);
    return from_principal(mass, mass / T(12) * Vec3<T>(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()));
  }

  /// Axis along body z; height is the full length.
  static MassProperties solid_cylinder(T mass, T radius, T height) {
    require_positive(radius, "cylinder radius");
    require_positive(height, "cylinder height");
    const T axial = mass * radius * radius / T(2);
    const T transverse = mass * (T(3) * radius * radius + height * height) / T(12);
    return from_principal(mass, Vec3<T>(transverse, transverse, axial));
  }

  /// Axis along body z: a cylinder of the given height capped by two hemispheres. Each
  /// hemisphere's centre of mass sits 3r/8 from its flat face; the parallel-axis theorem puts
  /// the pair at I = m_h (2/5 r^2 + h^2/4 + 3 h r / 8) about a transverse axis through the middle.
  static MassProperties solid_capsule(T mass, T radius, T cylinder_height) {
    require_positive(radius, "capsule radius");
    if (!(cylinder_height >= T(0)) || !std::isfinite(cylinder_height))
      throw InvalidArgument(detail::concat("capsule cylinder height must be finite and >= 0, got ",
                                           cylinder_height));
    const T r = radius, h = cylinder_height;
    const T v_cyl = h, v_caps = T(4) / T(3) * r;  // volumes over pi r^2
    const T m_cyl = mass * v_cyl / (v_cyl + v_caps);
    const T m_caps = mass - m_cyl;
    const T axial = m_cyl * r * r / T(2) + m_caps * T(2) / T(5) * r * r;
    const T transverse = m_cyl * (r * r / T(4) + h * h / T(12)) +
                         m_caps * (T(2) / T(5) * r * r + h * h / T(4) + T(3) * h * r / T(8));
    return from_principal(mass, Vec3<T>(transverse, transverse, axial));
  }

  /// m (kg).
  [[nodiscard]] T mass() const { return mass_; }
  /// 1/m (1/kg).
  [[nodiscard]] T inverse_mass() const { return inv_mass_; }
  /// I0, the inertia tensor about the centre of mass in body axes (kg m^2).
  [[nodiscard]] const Mat3<T>& I_body() const { return I_body_; }
  /// I0^-1 (1/(kg m^2)).
  [[nodiscard]] const Mat3<T>& I_body_inverse() const { return I_body_inv_; }
  /// The body axes are principal axes: I_body is diagonal (exactly), so I0^-1 a is three products.
  [[nodiscard]] bool principal() const { return principal_; }
  /// The diagonal of I0^-1 (1/(kg m^2)); all of it when principal().
  [[nodiscard]] const Vec3<T>& I_body_inverse_diagonal() const { return I_body_inv_diagonal_; }
  /// I0^-1 a in the body frame, with the diagonal fast path.
  [[nodiscard]] Vec3<T> apply_inverse_inertia(const Vec3<T>& a_body) const {
    if (principal_) return I_body_inv_diagonal_.cwiseProduct(a_body);
    return I_body_inv_ * a_body;
  }
  /// I_body is a multiple of the identity: the world inertia is then R-independent, and the
  /// gyroscopic term w x I w vanishes.
  [[nodiscard]] bool isotropic() const { return isotropic_; }

  /// The same body in the scalar U (validated again in U).
  template <Scalar U>
  [[nodiscard]] MassProperties<U> cast() const {
    return MassProperties<U>(U(mass_), I_body_.template cast<U>());
  }

 private:
  static T tolerance() { return T(64) * std::numeric_limits<T>::epsilon(); }

  /// Relative slack of I1 + I2 >= I3. A lamina sits exactly on the bound, and its moments
  /// typically arrive through double (a decimal literal, a file, a command line): each carries
  /// up to half an ulp of double, so I1 + I2 - I3 can be off by eps_double I3 whatever T is;
  /// 4 eps_double covers that with room to spare. The eigensolver adds its own round-off in T
  /// (the 64 eps of tolerance()). At long double precision the double part dominates, in
  /// float the float part.
  static T triangle_tolerance() {
    return tolerance() + T(4) * T(std::numeric_limits<double>::epsilon());
  }

  static void require_positive(T value, const char* what) {
    if (!(value > T(0)) || !std::isfinite(value))
      throw InvalidArgument(detail::concat(what, " must be finite and > 0, got ", value));
  }

  static void validate(T mass, const Mat3<T>& I) {
    require_positive(mass, "mass");
    if (!I.allFinite())
      throw InvalidArgument(detail::concat("inertia tensor has a non-finite entry:\n", I));
    const T scale = I.cwiseAbs().maxCoeff();
    const T asymmetry = (I - I.transpose()).cwiseAbs().maxCoeff();
    if (asymmetry > tolerance() * scale)
      throw InvalidArgument(detail::concat("inertia tensor is not symmetric (max |I - I^T| = ",
                                           asymmetry, "):\n", I));
    const Vec3<T> moments = symmetric_eigen<T, 3>(T(0.5) * (I + I.transpose())).values;  // ascending
    if (!(moments[0] > T(0)))
      throw InvalidArgument(detail::concat("inertia tensor is not positive definite: principal moments ",
                                           moments.transpose()));
    if (moments[0] + moments[1] < moments[2] * (T(1) - triangle_tolerance()))
      throw InvalidArgument(detail::concat(
          "principal moments violate the triangle inequality I1 + I2 >= I3 (no rigid mass "
          "distribution has them): ",
          moments.transpose(), " (I1 + I2 - I3 = ", moments[0] + moments[1] - moments[2],
          ", beyond the relative tolerance ", triangle_tolerance(), ")"));
  }

  T mass_{};
  T inv_mass_{};
  Mat3<T> I_body_;
  Mat3<T> I_body_inv_;
  Vec3<T> I_body_inv_diagonal_;
  bool principal_{};
  bool isotropic_{};
};

}  // namespace rigid
