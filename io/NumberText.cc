#include "NumberText.h"

#include <fmt/format.h>

#include <cmath>

namespace sgf {

std::string significant(double x, int digits) { return fmt::format("{:.{}g}", x, digits); }

std::string significantOrDash(double x, int digits) { return std::isfinite(x) ? significant(x, digits) : "–"; }

std::string shortExponent(double x, int digits) { return withShortExponent(significant(x, digits)); }

std::string withShortExponent(std::string s) {
  if (const std::size_t e = s.find('e'); e != std::string::npos) {
    std::string exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent.erase(0, exponent.find_first_not_of("+-0"));
    s = s.substr(0, e) + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}

std::string thousands(long long n) {
  const std::string digits = fmt::format("{}", n < 0 ? -n : n);
  std::string out = n < 0 ? "-" : "";
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

}  // namespace sgf
