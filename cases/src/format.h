// The one number formatter of the tree: every report, table and log line writes its figures
// through these (printf conversions, so the text is the same on every platform).
#pragma once

#include <string>

namespace straw {

enum class Sign { when_negative, always };  // always: a leading '+' on positive values

/// `decimals` digits after the point (printf "%.*f").
std::string format_fixed(double v, int decimals, Sign sign = Sign::when_negative);
/// `digits` significant digits, fixed or exponent as shorter (printf "%.*g"; what an ostream
/// with precision(digits) writes).
std::string format_significant(double v, int digits, Sign sign = Sign::when_negative);
/// Up to 6 significant digits with the exponent as source code writes it: 2.11, 9.48e9, 1e-5.
std::string format_short(double v);
/// One digit before the point, `decimals` after, and an exponent (printf "%.*e").
std::string format_scientific(double v, int decimals);

}  // namespace straw
