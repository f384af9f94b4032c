// Matrices in controllable form (companion eq. 54), the Routh-Hurwitz test
// (companion eqs. 55, 57) and the blocks built from them: Gamma_3, Gamma_5 of
// companion eqs. 56a-b (paper (Pereira, Roque, Dimarogonas, ICRA 2018) eq. 17
// with errata E7), Gamma~_4 and Gamma_4 of companion eqs. 58a-b, and the scaled
// C_2 of companion eqs. 103f, 106b-c (errata E11).

#include "core/analysis/routh.hpp"

#include <stdexcept>

namespace barsim {

Eigen::MatrixXd companion_matrix(const Eigen::VectorXd& a) {
  const Eigen::Index n = a.size();
  if (n < 1) throw std::invalid_argument("companion_matrix: expected at least one coefficient");
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) c(i, i + 1) = 1.0;
  c.row(n - 1) = -a.transpose();
  return c;
}

Eigen::MatrixXd gamma3(double f_p, double f_d, double k_p, double k_d) {
  Eigen::VectorXd a(3);
  a << f_d * (k_p + f_p), f_d * k_d + f_p, f_d;
  return companion_matrix(a);
}

Eigen::MatrixXd gamma5(double q, double f_p, double f_d, double k_p, double k_d) {
  Eigen::VectorXd b1(5), b2(5);
  b1 << f_p * k_p, f_p * k_d, k_p, k_d, 1.0;
  b2 << 0.0, 0.0, f_d, 1.0, 0.0;
  return companion_matrix(f_d * b1 + f_p * (1.0 + q) * b2);
}

Eigen::MatrixXd gamma4_tilde(double q_tilde, double q, double f_p, double k_p, double k_d) {
  Eigen::VectorXd a(4);
  a << f_p * (k_p + f_p * q * q_tilde), f_p * k_d, k_p + f_p * (1.0 + q), k_d;
  return companion_matrix(a);
}

Eigen::MatrixXd gamma4(double q, double f_p, double k_p, double k_d) { return gamma4_tilde(0.0, q, f_p, k_p, k_d); }

Eigen::MatrixXd pd_block(double gamma, double k_p, double k_d) {
  Eigen::VectorXd a(2);
  a << gamma * k_p, gamma * k_d;
  return companion_matrix(a);
}

RouthResult routh_hurwitz(const Eigen::VectorXd& a) {
  const Eigen::Index n = a.size();
  // Polynomial coefficients from the highest power: 1, a_{n-1}, ..., a_0.
  std::vector<double> coefficients(static_cast<size_t>(n + 1));
  coefficients[0] = 1.0;
  for (Eigen::Index k = 0; k < n; ++k) coefficients[static_cast<size_t>(k + 1)] = a(n - 1 - k);
  const size_t width = static_cast<size_t>(n / 2 + 1);
  std::vector<std::vector<double>> table(static_cast<size_t>(n + 1), std::vector<double>(width + 1, 0.0));
  for (size_t k = 0; k < coefficients.size(); ++k) table[k % 2][k / 2] = coefficients[k];

  RouthResult result;
  result.hurwitz = true;
  for (size_t row = 0; row < table.size(); ++row) {
    if (row >= 2) {
      const std::vector<double>& up = table[row - 1];
      const std::vector<double>& up2 = table[row - 2];
      for (size_t col = 0; col < width; ++col) {
        table[row][col] = up[0] == 0.0 ? 0.0 : (up[0] * up2[col + 1] - up2[0] * up[col + 1]) / up[0];
      }
    }
    result.first_column.push_back(table[row][0]);
    if (!(table[row][0] > 0.0)) result.hurwitz = false;
  }
  return result;
}

Eigen::VectorXd controllable_form_coefficients(const Eigen::MatrixXd& c) { return -c.row(c.rows() - 1).transpose(); }

}  // namespace barsim
