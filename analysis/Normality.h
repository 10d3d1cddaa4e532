#pragma once
// Normality tests with p-values, for analysis/README.md §5's check that the fatigue parameters are *not*
// normally distributed even for Gaussian PSD noise: Shapiro–Wilk (the most powerful omnibus test for
// small samples), Anderson–Darling (weights the tails) and Jarque–Bera (moment-based, asymptotic),
// each on the raw values and on their logarithms (log-normality).
//
// H0 of every test: the sample comes from a normal distribution of unknown mean and variance.
// A small p-value rejects normality. A degenerate sample (too few values, all values equal) gives a
// result with valid = false and NaN statistic and p-value, never an error; non-finite input is BadInput.
#include <cstddef>
#include <string>
#include <vector>

namespace sgf {

struct NormalityTest {
  std::string name;              // "Shapiro-Wilk", "Anderson-Darling", "Jarque-Bera"
  std::size_t n = 0;
  double statistic = 0;          // W, A² or JB
  double adjustedStatistic = 0;  // Anderson–Darling: A*² = A²(1 + 0.75/n + 2.25/n²); the others: = statistic
  double pValue = 0;
  bool valid = false;            // statistic and p-value computed within the method's validated range
  std::string note;              // why not valid, or a caveat on the p-value
};

/// Shapiro–Wilk W with Royston's approximations (Royston 1992, 1995: algorithm AS R94): coefficients
/// from normal scores m_i = Φ⁻¹((i − 3/8)/(n + 1/4)) with polynomial corrections of the two extreme
/// ones, the exact p-value for n = 3, and a normalising transformation of ln(1 − W) for 4 ≤ n ≤ 11 and
/// n ≥ 12. Valid for 3 ≤ n ≤ 5000; above 5000 W and p are still computed but valid = false.
NormalityTest shapiroWilk(const std::vector<double>& x);

/// Anderson–Darling A² against the normal with mean and standard deviation (n − 1) estimated from the
/// sample, the modified statistic A*² = A²(1 + 0.75/n + 2.25/n²) and its p-value from the piecewise
/// formulas of D'Agostino & Stephens (1986, Table 4.9; as in R's nortest::ad.test). Needs n ≥ 8.
NormalityTest andersonDarling(const std::vector<double>& x);

/// D'Agostino & Stephens' p-value for the modified statistic A*² (four exponential-quadratic pieces
/// split at 0.2, 0.34 and 0.6), clamped to [0, 1]; held at its minimum beyond A*² ≈ 153.
double andersonDarlingPValue(double adjustedStatistic);

/// Jarque–Bera JB = n/6·(g1² + g2²/4) with the moment skewness g1 and excess kurtosis g2 (divisor n);
/// p-value from its asymptotic χ²(2) law, only approximate for small n (at n = 20 it rejects about 2 %
/// of normal samples at the 5 % level, i.e. it is conservative; `note` says so below n = 100). Needs n ≥ 3.
NormalityTest jarqueBera(const std::vector<double>& x);

struct NormalityTests {
  NormalityTest shapiroWilk, andersonDarling, jarqueBera;
};

NormalityTests normalityTests(const std::vector<double>& x);

struct NormalityReport {
  NormalityTests raw;  // on x
  NormalityTests log;  // on ln x (log-normality); all invalid with a note when some x ≤ 0
  bool logApplicable = false;
};

/// All three tests on x and on ln x.
NormalityReport normalityOfRawAndLog(const std::vector<double>& x);

}  // namespace sgf
