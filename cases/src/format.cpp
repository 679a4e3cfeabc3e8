#include "cases/src/format.h"

#include <cstdio>

namespace straw {

namespace {
std::string printf_double(const char* conversion, int precision, double v) {
  char b[64];
  std::snprintf(b, sizeof b, conversion, precision, v);
  return b;
}
}  // namespace

std::string format_fixed(double v, int decimals, Sign sign) {
  return printf_double(sign == Sign::always ? "%+.*f" : "%.*f", decimals, v);
}

std::string format_significant(double v, int digits, Sign sign) {
  return printf_double(sign == Sign::always ? "%+.*g" : "%.*g", digits, v);
}

std::string format_short(double v) {
  std::string s = printf_double("%.*g", 6, v);
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  exponent.erase(0, exponent.find_first_not_of("+-0"));
  return s.substr(0, e + 1) + (negative ? "-" : "") + (exponent.empty() ? "0" : exponent);
}

std::string format_scientific(double v, int decimals) { return printf_double("%.*e", decimals, v); }

}  // namespace straw
