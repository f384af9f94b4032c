// Small fixed-size vector helpers shared by the model, the controller and the
// analysis. Every function is templated on the scalar so that the same code
// runs in double (simulation) and in std::complex<double> (complex-step
// derivatives, analysis). None of them conjugates: Eigen's dot() and norm()
// conjugate complex operands, which would break complex-step differentiation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <complex>

namespace barsim {

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
using Vector3 = Vec3<double>;
using Matrix3 = Mat3<double>;

/// a^T b without conjugation.
template <typename S>
S dot(const Vec3<S>& a, const Vec3<S>& b) {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}

/// a x b = S(a) b.
template <typename S>
Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return Vec3<S>(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
}

/// The skew-symmetric matrix S(a) with S(a) b = a x b (paper, Section II).
template <typename S>
Mat3<S> skew(const Vec3<S>& a) {
  Mat3<S> m;
  m << S(0), -a(2), a(1), a(2), S(0), -a(0), -a(1), a(0), S(0);
  return m;
}

template <typename S>
S squared_norm(const Vec3<S>& a) {
  return dot(a, a);
}

/// sqrt(a^T a): holomorphic, so complex-step derivatives stay exact.
template <typename S>
S euclidean_norm(const Vec3<S>& a) {
  using std::sqrt;
  return sqrt(dot(a, a));
}

inline const Vector3 kE1{1.0, 0.0, 0.0};
inline const Vector3 kE2{0.0, 1.0, 0.0};
inline const Vector3 kE3{0.0, 0.0, 1.0};

/// Cast a double vector into another scalar type.
template <typename S>
Vec3<S> lift(const Vector3& a) {
  return a.template cast<S>();
}

}  // namespace barsim
