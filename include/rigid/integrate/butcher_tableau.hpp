#pragma once
/// @file
/// Explicit Butcher tableaux with exact rational coefficients, so that a long double run is
/// not limited by double-rounded constants. A new explicit scheme is one more table here.

#include <array>
#include <string_view>

namespace rigid {

/// An exact rational number num / den, a Butcher coefficient.
struct Rational {
  long long num = 0;  ///< numerator
  long long den = 1;  ///< denominator, > 0
  /// The coefficient is 0 (its stage term is skipped).
  [[nodiscard]] constexpr bool is_zero() const { return num == 0; }
  /// num / den in the scalar T, rounded once.
  template <typename T>
  [[nodiscard]] constexpr T as() const {
    return T(num) / T(den);
  }
};

/// A tableau type provides: stages, order, name, lie_name, a[stages][stages] (strictly lower
/// triangular), b[stages], c[stages].
template <typename B>
concept ButcherTableau = requires {
  { B::stages } -> std::convertible_to<int>;
  { B::order } -> std::convertible_to<int>;
  { B::name } -> std::convertible_to<std::string_view>;
  { B::lie_name } -> std::convertible_to<std::string_view>;
  B::a;
  B::b;
  B::c;
};

namespace tableau {

/// Forward Euler: s1 = s0 + h f(s0).
struct Euler {
  /// The tableau: stages and order, the names the examples accept (explicit and Lie-group
  /// scheme), a (strictly lower triangular), b (weights), c (nodes).
  ///@{
  static constexpr int stages = 1, order = 1;
  static constexpr std::string_view name = "euler", lie_name = "lie-euler";
  static constexpr std::array<std::array<Rational, 1>, 1> a{{{}}};
  static constexpr std::array<Rational, 1> b{{{1}}};
  static constexpr std::array<Rational, 1> c{{{0}}};
  ///@}
};

/// Explicit midpoint: the rate at a half step.
struct Midpoint {
  /// The tableau: stages and order, the names the examples accept (explicit and Lie-group
  /// scheme), a (strictly lower triangular), b (weights), c (nodes).
  ///@{
  static constexpr int stages = 2, order = 2;
  static constexpr std::string_view name = "midpoint", lie_name = "lie-midpoint";
  static constexpr std::array<std::array<Rational, 2>, 2> a{{{}, {{{1, 2}, {}}}}};
  static constexpr std::array<Rational, 2> b{{{0}, {1}}};
  static constexpr std::array<Rational, 2> c{{{0}, {1, 2}}};
  ///@}
};

/// Heun's method (explicit trapezoid).
struct Heun {
  /// The tableau: stages and order, the names the examples accept (explicit and Lie-group
  /// scheme), a (strictly lower triangular), b (weights), c (nodes).
  ///@{
  static constexpr int stages = 2, order = 2;
  static constexpr std::string_view name = "heun", lie_name = "lie-heun";
  static constexpr std::array<std::array<Rational, 2>, 2> a{{{}, {{{1}, {}}}}};
  static constexpr std::array<Rational, 2> b{{{1, 2}, {1, 2}}};
  static constexpr std::array<Rational, 2> c{{{0}, {1}}};
  ///@}
};

/// Kutta's third-order method.
struct Kutta3 {
  /// The tableau: stages and order, the names the examples accept (explicit and Lie-group
  /// scheme), a (strictly lower triangular), b (weights), c (nodes).
  ///@{
  static constexpr int stages = 3, order = 3;
  static constexpr std::string_view name = "rk3", lie_name = "lie-rk3";
  static constexpr std::array<std::array<Rational, 3>, 3> a{
      {{}, {{{1, 2}, {}, {}}}, {{{-1}, {2}, {}}}}};
  static constexpr std::array<Rational, 3> b{{{1, 6}, {2, 3}, {1, 6}}};
  static constexpr std::array<Rational, 3> c{{{0}, {1, 2}, {1}}};
  ///@}
};

/// The classic fourth-order Runge-Kutta method.
struct ClassicRk4 {
  /// The tableau: stages and order, the names the examples accept (explicit and Lie-group
  /// scheme), a (strictly lower triangular), b (weights), c (nodes).
  ///@{
  static constexpr int stages = 4, order = 4;
  static constexpr std::string_view name = "rk4", lie_name = "lie-rk4";
  static constexpr std::array<std::array<Rational, 4>, 4> a{
      {{}, {{{1, 2}, {}, {}, {}}}, {{{0}, {1, 2}, {}, {}}}, {{{0}, {0}, {1}, {}}}}};
  static constexpr std::array<Rational, 4> b{{{1, 6}, {1, 3}, {1, 3}, {1, 6}}};
  static constexpr std::array<Rational, 4> c{{{0}, {1, 2}, {1, 2}, {1}}};
  ///@}
};

}  // namespace tableau
}  // namespace rigid
