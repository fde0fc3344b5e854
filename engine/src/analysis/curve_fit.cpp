#include "shaker/analysis/curve_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace shaker::analysis {

namespace {

double scaled(const PolynomialFit& f, double x) { return (x - f.centre) / f.scale; }

}  // namespace

double PolynomialFit::value(double x) const {
  const double s = scaled(*this, x);
  double v = 0;
  for (int k = degree(); k >= 0; --k) v = v * s + coefficients[k];
  return v;
}

double PolynomialFit::slope(double x) const {
  const double s = scaled(*this, x);
  double v = 0;
  for (int k = degree(); k >= 1; --k) v = v * s + k * coefficients[k];
  return v / scale;
}

double PolynomialFit::curvature(double x) const {
  const double s = scaled(*this, x);
  double v = 0;
  for (int k = degree(); k >= 2; --k) v = v * s + k * (k - 1) * coefficients[k];
  return v / (scale * scale);
}

double PolynomialFit::third_derivative(double x) const {
  const double s = scaled(*this, x);
  double v = 0;
  for (int k = degree(); k >= 3; --k) v = v * s + k * (k - 1) * (k - 2) * coefficients[k];
  return v / (scale * scale * scale);
}

double PolynomialFit::slope_error(double x) const {
  const double s = scaled(*this, x);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(coefficients.size());
  for (int k = 1; k <= degree(); ++k) g[k] = k * std::pow(s, k - 1) / scale;
  return std::sqrt(std::max(0.0, g.dot(covariance * g)));
}

double PolynomialFit::integral(double a, double b) const {
  const double sa = scaled(*this, a), sb = scaled(*this, b);
  double total = 0;
  for (int k = 0; k <= degree(); ++k) total += coefficients[k] * (std::pow(sb, k + 1) - std::pow(sa, k + 1)) / (k + 1);
  return total * scale;
}

PolynomialFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& error, int degree) {
  const std::size_t n = x.size();
  if (degree < 1) throw std::invalid_argument("fit degree " + std::to_string(degree) + " must be at least 1");
  if (y.size() != n || error.size() != n) throw std::invalid_argument("fit: x, y and errors differ in length");
  if (n < static_cast<std::size_t>(degree) + 2)
    throw std::invalid_argument("a fit of degree " + std::to_string(degree) + " needs at least " +
                                std::to_string(degree + 2) + " points, not " + std::to_string(n));
  for (const double e : error)
    if (!(e > 0) || !std::isfinite(e)) throw std::invalid_argument("fit: an error is not positive and finite");
  PolynomialFit f;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  f.centre = 0.5 * (*lo + *hi);
  f.scale = *hi > *lo ? 0.5 * (*hi - *lo) : 1.0;
  const int m = degree + 1;
  Eigen::MatrixXd a(n, m);
  Eigen::VectorXd b(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = scaled(f, x[i]);
    double power = 1;
    for (int k = 0; k < m; ++k, power *= s) a(i, k) = power / error[i];
    b[i] = y[i] / error[i];
  }
  // QR rather than the normal equations: the Vandermonde columns are close to dependent.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  f.coefficients = qr.solve(b);
  f.covariance = (a.transpose() * a).inverse();
  f.chi2 = (a * f.coefficients - b).squaredNorm();
  f.dof = static_cast<int>(n) - m;
  return f;
}

}  // namespace shaker::analysis
