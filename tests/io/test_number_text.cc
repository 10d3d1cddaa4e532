// The one number formatter (io/NumberText.h): digit for digit what printf's "%.*g" printed in each of
// the places it replaced, and the short forms of the plans and tables.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "NumberText.h"

namespace sgf {
namespace {

std::string printfG(double x, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  return buf;
}

TEST(NumberText, SignificantIsPrintfsG) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const double x : {0.0, -0.0, 1.0, 0.05, 0.1 + 0.2, 9.9995, 999.5, 2.5, 0.125, 1e6, 1.23456789e7, 1e-5, 5e-324,
                         1e300, nan, -nan, inf, -inf})
    for (int d = 1; d <= 17; ++d) EXPECT_EQ(significant(x, d), printfG(x, d)) << x << " " << d;
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> exponent(-20, 20);
  for (int i = 0; i < 20000; ++i) {
    const double x = std::pow(10.0, exponent(random)) * (i % 2 ? -1 : 1);
    const int d = 1 + i % 17;
    ASSERT_EQ(significant(x, d), printfG(x, d)) << x << " " << d;
  }
  EXPECT_EQ(significant(1234567, 3), "1.23e+06");
  EXPECT_EQ(significant(0.5, 3), "0.5");
}

TEST(NumberText, ShortFormsAndDashes) {
  EXPECT_EQ(shortExponent(2e7, 3), "2e7");
  EXPECT_EQ(shortExponent(1.4e-3, 3), "0.0014");
  EXPECT_EQ(shortExponent(1.4e-5, 3), "1.4e-5");
  EXPECT_EQ(shortExponent(1.26e12, 2), "1.3e12");
  EXPECT_EQ(shortExponent(312.5, 3), "312");
  EXPECT_EQ(withShortExponent("2.5e-07"), "2.5e-7");
  EXPECT_EQ(withShortExponent("1e+15"), "1e15");
  EXPECT_EQ(withShortExponent("0.25"), "0.25");
  EXPECT_EQ(significantOrDash(std::nan(""), 3), "–");
  EXPECT_EQ(significantOrDash(-std::numeric_limits<double>::infinity(), 3), "–");
  EXPECT_EQ(significantOrDash(0.123456, 2), "0.12");
  EXPECT_EQ(thousands(0), "0");
  EXPECT_EQ(thousands(999), "999");
  EXPECT_EQ(thousands(1000), "1,000");
  EXPECT_EQ(thousands(999999), "999,999");
  EXPECT_EQ(thousands(1234567), "1,234,567");
  EXPECT_EQ(thousands(-1234), "-1,234");
}

}  // namespace
}  // namespace sgf
