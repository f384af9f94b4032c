// Matrices in controllable form and the Routh-Hurwitz test (paper Section V,
// companion Section V, eqs. 54-57).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace barsim {

/// C_n(a) of companion eq. 54: ones on the superdiagonal and -a in the last
/// row, so its characteristic polynomial is s^n + a_{n-1} s^{n-1} + ... + a_0.
Eigen::MatrixXd companion_matrix(const Eigen::VectorXd& a);

/// Gamma_3(f, k) = C_3((f_d (k_p + f_p), f_d k_d + f_p, f_d)) (companion 56a).
Eigen::MatrixXd gamma3(double f_p, double f_d, double k_p, double k_d);

/// Gamma_5(q, f, k) = C_5(f_d (f_p k_p, f_p k_d, k_p, k_d, 1) + f_p (1 + q) (0, 0, f_d, 1, 0))
/// (companion 56b; errata E7: the paper's eq. 17 lacks f_p in a_0).
Eigen::MatrixXd gamma5(double q, double f_p, double f_d, double k_p, double k_d);

/// Gamma~_4(q~, q, f_p, k) = C_4((f_p (k_p + f_p q q~), f_p k_d, k_p + f_p (1 + q), k_d)) (companion 58a):
/// the fully-actuated limit of Gamma_5 when q~ = 0 (Gamma_4 of 58b).
Eigen::MatrixXd gamma4_tilde(double q_tilde, double q, double f_p, double k_p, double k_d);

/// Gamma_4(q, f_p, k) = Gamma~_4(0, q, f_p, k) (companion 58b).
Eigen::MatrixXd gamma4(double q, double f_p, double k_p, double k_d);

/// C_2((k_p, k_d)) scaled by gamma: [[0, 1], [-gamma k_p, -gamma k_d]] (the blocks printed
/// "C2(-gamma (k_p, k_d))" in companion 103f, 106b-c mean this: errata E11).
Eigen::MatrixXd pd_block(double gamma, double k_p, double k_d);

/// First column of the Routh table of s^n + a_{n-1} s^{n-1} + ... + a_0 and
/// whether all its entries are positive (the polynomial is Hurwitz).
struct RouthResult {
  std::vector<double> first_column;
  bool hurwitz = false;
};
RouthResult routh_hurwitz(const Eigen::VectorXd& a);

/// The coefficients a of the last row of a matrix in controllable form.
Eigen::VectorXd controllable_form_coefficients(const Eigen::MatrixXd& c);

}  // namespace barsim
