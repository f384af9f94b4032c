// Unit tests for core/sim/wind: the Dryden filters' exact sampling (their
// stationary variance sigma^2, Van Loan's noise covariance consistent with
// it at any step), the long-run statistics of the gusts against the Dryden
// correlation functions, the gust's axes, and the seeding.
#include "core/sim/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

namespace barsim {
namespace {

/// The Dryden correlation functions (MIL-F-8785C) divided by sigma^2:
/// along-wind exp(-V t / L), across-wind (1 - V t / (2 L)) exp(-V t / L).
double along_correlation(double t, double V, double L) { return std::exp(-V * t / L); }
double across_correlation(double t, double V, double L) { return (1.0 - V * t / (2.0 * L)) * std::exp(-V * t / L); }

template <int N>
Eigen::Matrix<double, N, N> covariance(const Eigen::Matrix<double, N, N>& factor) {
  return factor * factor.transpose();
}

TEST(Wind, EachFilterIsStationaryAtSigmaAndItsStepNoiseKeepsItSoAtAnyStep) {
  const double V = 8.0, sigma = 1.7, L = 50.0;
  // L/V = 6.25 s: from 1e-6 of it to the largest step the scenario allows, 100 of it.
  for (const double h : {1e-5, 1e-3, 0.01, 0.5, 5.0, 62.5, 625.0}) {
    const SampledFilter<1> u = dryden_along_wind(V, sigma, L, h);
    const SampledFilter<2> v = dryden_across_wind(V, sigma, L, h);
    const auto P_u = covariance<1>(u.stationary);
    const auto P_v = covariance<2>(v.stationary);
    EXPECT_NEAR((u.output * P_u * u.output.transpose())(0), sigma * sigma, 1e-12) << "h = " << h;
    EXPECT_NEAR((v.output * P_v * v.output.transpose())(0), sigma * sigma, 1e-12) << "h = " << h;
    // Stationary: P = Phi P Phi' + Q_d.
    const Eigen::Matrix<double, 1, 1> residual_u =
        P_u - u.transition * P_u * u.transition.transpose() - covariance<1>(u.noise);
    const Eigen::Matrix2d residual_v = P_v - v.transition * P_v * v.transition.transpose() - covariance<2>(v.noise);
    EXPECT_LT(residual_u.cwiseAbs().maxCoeff(), 1e-12 * P_u.norm()) << "h = " << h;
    EXPECT_LT(residual_v.cwiseAbs().maxCoeff(), 1e-9 * P_v.norm()) << "h = " << h;
    // The one-step correlation of the output is the Dryden correlation at h.
    const double rho_u = (u.output * u.transition * P_u * u.output.transpose())(0) / (sigma * sigma);
    const double rho_v = (v.output * v.transition * P_v * v.output.transpose())(0) / (sigma * sigma);
    EXPECT_NEAR(rho_u, along_correlation(h, V, L), 1e-12) << "h = " << h;
    EXPECT_NEAR(rho_v, across_correlation(h, V, L), 1e-10) << "h = " << h;
  }
}

/// Sample statistics of one gust component against its correlation rho(k h).
struct Statistics {
  double mean = 0.0, variance = 0.0, lag_one = 0.0;
};

Statistics statistics(const std::vector<double>& x) {
  Statistics s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  double lagged = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    s.variance += (x[k] - s.mean) * (x[k] - s.mean);
    if (k + 1 < x.size()) lagged += (x[k] - s.mean) * (x[k + 1] - s.mean);
  }
  s.lag_one = lagged / s.variance;
  s.variance /= static_cast<double>(x.size());
  return s;
}

/// Expects the sample to match a process of standard deviation sigma and
/// correlation rho(k): mean, variance and lag-one correlation each within 5
/// of their large-sample standard errors (Bartlett's formulas).
/// Expects the sample to match a process of standard deviation sigma and
/// correlation rho(k) at lag k: mean, variance and lag-one correlation each
/// within 5 of their large-sample standard errors (Bartlett's formulas).
/// Returns that standard error of the lag-one correlation.
double expect_matches(const std::vector<double>& x, double sigma, const std::function<double(int)>& rho,
                      const char* name) {
  const double N = static_cast<double>(x.size());
  int K = 1;
  while (std::abs(rho(K)) > 1e-12) ++K;
  double sum_rho = 0.0, sum_rho2 = 0.0, bartlett = 0.0;
  for (int k = -K - 1; k <= K + 1; ++k) {
    const double r = rho(std::abs(k));
    sum_rho += r;
    sum_rho2 += r * r;
    const double term = rho(std::abs(k + 1)) + rho(std::abs(k - 1)) - 2.0 * rho(1) * r;
    bartlett += term * term;
  }
  const Statistics s = statistics(x);
  const double se_lag_one = std::sqrt(bartlett / N);
  EXPECT_NEAR(s.mean, 0.0, 5.0 * sigma * std::sqrt(sum_rho / N)) << name;
  EXPECT_NEAR(s.variance, sigma * sigma, 5.0 * sigma * sigma * std::sqrt(2.0 * sum_rho2 / N)) << name;
  EXPECT_NEAR(s.lag_one, rho(1), 5.0 * se_lag_one) << name;
  return se_lag_one;
}

TEST(Wind, LongRunGustsHaveTheirSigmaAndTheDrydenCorrelationsAlongTheirAxes) {
  WindSettings settings;
  settings.mean = Vector3(6.0, 8.0, 0.0);  // V = 10 m/s
  settings.gust_intensity = 1.5;
  settings.gust_length = 5.0;  // L/V = 0.5 s
  const double h = 0.05, V = 10.0, L = 5.0;
  Wind wind(settings, h, 42);
  const Vector3 e_u(0.6, 0.8, 0.0), e_v(-0.8, 0.6, 0.0);
  const int steps = 400'000;
  std::vector<double> u, v, w;
  u.reserve(steps);
  v.reserve(steps);
  w.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    const Vector3 gust = wind.air_velocity() - settings.mean;
    u.push_back(gust.dot(e_u));
    v.push_back(gust.dot(e_v));
    w.push_back(gust.z());
    wind.advance();
  }
  const auto along = [&](int k) { return along_correlation(k * h, V, L); };
  const auto across = [&](int k) { return across_correlation(k * h, V, L); };
  const double se = expect_matches(u, 1.5, along, "along-wind");
  expect_matches(v, 1.5, across, "crosswind");
  expect_matches(w, 1.5, across, "vertical");
  // The sample tells the two filters apart: swapping them would fail.
  EXPECT_LT(10.0 * se, along(1) - across(1));
}

TEST(Wind, TheSameSeedGivesTheSameGustsAndAnotherSeedOthers) {
  WindSettings settings;
  settings.mean = Vector3(4.0, 0.0, 0.5);
  settings.gust_intensity = 1.0;
  Wind a(settings, 0.01, 7), b(settings, 0.01, 7), c(settings, 0.01, 8);
  int differ = 0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(a.air_velocity(), b.air_velocity()) << "step " << k;
    differ += a.air_velocity() != c.air_velocity();
    a.advance();
    b.advance();
    c.advance();
  }
  EXPECT_EQ(differ, 1000);
}

TEST(Wind, WithoutGustsTheAirMovesAtTheMeanWind) {
  WindSettings settings;
  settings.mean = Vector3(1.0, -2.0, 0.3);
  Wind wind(settings, 0.01, 1);
  for (int k = 0; k < 10; ++k, wind.advance()) EXPECT_EQ(wind.air_velocity(), settings.mean);
}

TEST(Wind, RefusesGustsWithoutAHorizontalMeanWind) {
  WindSettings settings;
  settings.gust_intensity = 1.0;
  EXPECT_THROW(Wind(settings, 0.01, 1), std::invalid_argument) << "no mean wind: no time scale L/V";
  settings.mean = Vector3(0.0, 0.0, 2.0);
  EXPECT_THROW(Wind(settings, 0.01, 1), std::invalid_argument) << "no horizontal direction for the along-wind gust";
  EXPECT_THROW(dryden_along_wind(1.0, 1.0, 0.0, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace barsim
