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

std::string format_scientific(double v, int decimals) { return printf_double("%.*e", decimals, v); }

}  // namespace straw
