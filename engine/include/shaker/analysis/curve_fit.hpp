#pragma once
// Weighted least-squares polynomial fit of y(x) with the covariance of its coefficients,
// for the smooth curves the equation-of-state analysis reads slopes and roots off. The
// polynomial is in the scaled variable s = (x - centre) / scale, s in [-1, 1] over the
// data, so that the normal equations stay well conditioned at degree 5 or 6.
#include <Eigen/Dense>

#include <cmath>
#include <vector>

namespace shaker::analysis {

struct PolynomialFit {
  Eigen::VectorXd coefficients;  // of s^0 .. s^degree
  Eigen::MatrixXd covariance;    // of the coefficients, from the data's standard errors
  double centre = 0, scale = 1;
  double chi2 = 0;  // sum of squared residuals in units of the errors
  int dof = 0;      // points - coefficients

  int degree() const { return static_cast<int>(coefficients.size()) - 1; }
  double value(double x) const;
  double slope(double x) const;      // dy/dx
  double curvature(double x) const;  // d2y/dx2
  double third_derivative(double x) const;
  // Standard error of the fitted slope at x, from the coefficients' covariance.
  double slope_error(double x) const;
  // Integral of y over [a, b], exact.
  double integral(double a, double b) const;
};

// Fits y = sum_k c_k s^k to the points (x_i, y_i) with standard errors e_i > 0. Throws
// std::invalid_argument when there are fewer than degree + 2 points (no degree of freedom
// left to judge the fit) or an error is not positive.
PolynomialFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<double>& error, int degree);

// The roots of f in [a, b]: sign changes on a grid of `cells` cells, each refined by
// bisection to round-off. A root that touches zero without a sign change is not found.
template <class F>
std::vector<double> roots_in(F&& f, double a, double b, int cells = 2000) {
  std::vector<double> roots;
  double x0 = a, f0 = f(a);
  for (int k = 1; k <= cells; ++k) {
    const double x1 = a + (b - a) * k / cells, f1 = f(x1);
    if ((f0 < 0) != (f1 < 0)) {
      double lo = x0, hi = x1, flo = f0;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * (1 + std::abs(lo)); ++it) {
        const double mid = 0.5 * (lo + hi), fm = f(mid);
        if ((fm < 0) == (flo < 0)) {
          lo = mid, flo = fm;
        } else {
          hi = mid;
        }
      }
      roots.push_back(0.5 * (lo + hi));
    }
    x0 = x1, f0 = f1;
  }
  return roots;
}

}  // namespace shaker::analysis
