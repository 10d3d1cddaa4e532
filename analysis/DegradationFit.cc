#include "DegradationFit.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <cmath>
#include <limits>

#include "DegradationModel.h"

namespace sgf {

namespace {

struct Data {
  const std::vector<double>* delta;
  double nu, deltaF;
};

// Sum of squared misfits as a function of u = ln θ.
double misfit(double u, void* raw) {
  const Data& d = *static_cast<const Data*>(raw);
  const double theta = std::exp(u);
  double sum = 0;
  for (std::size_t k = 1; k < d.delta->size(); ++k) {  // δ_1 ≡ 1 is the normalisation, not data
    const double model = alloteyElNaggarDelta((k + 1) / d.nu, theta, d.deltaF);
    const double e = model - (*d.delta)[k];
    sum += e * e;
  }
  return sum;
}

}  // namespace

ThetaFit fitTheta(const std::vector<double>& delta, double nu, double deltaF) {
  ThetaFit fit;
  fit.points = static_cast<int>(delta.size()) - 1;
  if (fit.points < 1 || !(nu > 0)) return fit;
  Data data{&delta, nu, deltaF};
  const double lo = std::log(0.01), hi = std::log(100.0);
  const int grid = 200;
  double bestU = lo, best = std::numeric_limits<double>::infinity();
  for (int g = 0; g <= grid; ++g) {
    const double u = lo + (hi - lo) * g / grid;
    const double f = misfit(u, &data);
    if (f < best) { best = f; bestU = u; }
  }
  const double h = (hi - lo) / grid;
  double u = bestU;
  if (bestU > lo && bestU < hi) {  // refine inside the bracketing grid cell pair
    gsl_function fn{&misfit, &data};
    gsl_min_fminimizer* m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    if (gsl_min_fminimizer_set(m, &fn, bestU, bestU - h, bestU + h) == GSL_SUCCESS) {
      for (int it = 0; it < 100; ++it) {
        gsl_min_fminimizer_iterate(m);
        if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m), 1e-10, 0) == GSL_SUCCESS) break;
      }
      u = gsl_min_fminimizer_x_minimum(m);
    }
    gsl_set_error_handler(old);
    gsl_min_fminimizer_free(m);
  }
  const double f0 = misfit(u, &data);
  fit.theta = std::exp(u);
  fit.residual = std::sqrt(f0 / fit.points);
  // Curvature of the misfit in ln θ: var(ln θ) ≈ 2·s²/f'' with s² = f/(n − 1).
  const double step = 1e-3;
  const double curvature = (misfit(u + step, &data) - 2 * f0 + misfit(u - step, &data)) / (step * step);
  const double s2 = fit.points > 1 ? f0 / (fit.points - 1) : 0.0;
  fit.logThetaStdError = curvature > 0 ? std::sqrt(2 * std::max(s2, 1e-12) / curvature) : INFINITY;
  fit.identifiable = fit.points >= 3 && fit.logThetaStdError <= 1.0 && bestU > lo && bestU < hi;
  return fit;
}

double fitIdrissExponent(const std::vector<double>& delta) {
  double sxy = 0, sxx = 0;
  for (std::size_t k = 1; k < delta.size(); ++k) {  // N = 1 gives ln N = 0: no information
    if (!(delta[k] > 0)) break;
    const double x = std::log(static_cast<double>(k + 1)), y = std::log(delta[k]);
    sxy += x * y;
    sxx += x * x;
  }
  return sxx > 0 ? -sxy / sxx : 0.0;
}

}  // namespace sgf
