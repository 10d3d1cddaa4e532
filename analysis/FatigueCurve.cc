#include "FatigueCurve.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>

#include <cmath>

namespace sgf {

FatigueLine fitFatigueLine(const std::vector<double>& nu, const std::vector<double>& csr) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < nu.size() && k < csr.size(); ++k)
    if (nu[k] > 0 && std::isfinite(nu[k]) && std::isfinite(csr[k])) {
      x.push_back(std::log10(nu[k]));
      y.push_back(csr[k]);
    }
  FatigueLine line;
  line.points = static_cast<int>(x.size());
  if (x.size() < 2) return line;
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  line.s1 = c0;
  line.ks = -c1;
  double mean = 0, tss = 0;
  for (double v : y) mean += v;
  mean /= y.size();
  for (double v : y) tss += (v - mean) * (v - mean);
  line.rSquared = tss > 0 ? 1 - sumsq / tss : 1.0;
  const std::size_t dof = x.size() - 2;
  if (dof > 0) {
    const double t = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(dof));
    line.s1HalfWidth = t * std::sqrt(cov00);
    line.ksHalfWidth = t * std::sqrt(cov11);
  } else {
    line.s1HalfWidth = line.ksHalfWidth = NAN;
  }
  return line;
}

}  // namespace sgf
