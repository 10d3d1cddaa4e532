#pragma once
// Numbers as the reports, tables and messages print them: one formatter for every folder, so a table
// and the line that quotes it round alike.
#include <string>

namespace sgf {

/// x to `digits` significant digits, as printf's "%.*g" writes it: 0.05, 1.23e+06, nan, inf.
std::string significant(double x, int digits);

/// significant(), or "–" for a NaN or an infinity: a table's cell for a value that does not exist.
std::string significantOrDash(double x, int digits);

/// significant() with the exponent written short, for text people read: 2e7, 1.4e-3.
std::string shortExponent(double x, int digits);

/// A number already written ("1.4e-05", "2e+07") with its exponent written short ("1.4e-5", "2e7").
std::string withShortExponent(std::string number);

/// A whole count with thousands separators: 1,234,567.
std::string thousands(long long n);

}  // namespace sgf
