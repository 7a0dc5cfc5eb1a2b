#include "json_appender.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdlib>

namespace bopbop::api {

std::string quoted_key(const std::string& name) { return nlohmann::json(name).dump() + ":"; }

namespace {

// 10^0 .. 10^22, each exact in a double: a product or quotient by one is correctly rounded.
constexpr std::array<double, 23> kPow10{1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// d.ddde-XX: the digits of the mantissa, then the exponent with a sign and two digits at least.
char* write_exponent_form(char* out, const char* digits, int count, int exponent) {
  *out++ = digits[0];
  if (count > 1) *out++ = '.';
  for (int i = 1; i < count; ++i) *out++ = digits[i];
  *out++ = 'e';
  *out++ = exponent < 0 ? '-' : '+';
  const int magnitude = std::abs(exponent);
  if (magnitude < 10) *out++ = '0';
  return std::to_chars(out, out + 4, magnitude).ptr;
}

// The digits with the point where `exponent` puts it: "123.45", "0.0012345", "1200".
char* write_fixed_form(char* out, const char* digits, int count, int exponent) {
  if (exponent < 0) {
    *out++ = '0';
    *out++ = '.';
    for (int i = -1; i > exponent; --i) *out++ = '0';
    for (int i = 0; i < count; ++i) *out++ = digits[i];
    return out;
  }
  for (int i = 0; i <= exponent; ++i) *out++ = i < count ? digits[i] : '0';
  if (count > exponent + 1) *out++ = '.';
  for (int i = exponent + 1; i < count; ++i) *out++ = digits[i];
  return out;
}

// |v| * 10^k rounded to an integer, or -1 when 10^k is beyond the table.
long long scaled_to(double magnitude, int k) {
  if (k > 22 || k < -22) return -1;
  return std::llround(k >= 0 ? magnitude * kPow10[k] : magnitude / kPow10[-k]);
}

}  // namespace

char* write_significant(char* first, char* last, double v, int digits) {
  if (v == 0.0) return std::to_chars(first, last, 0).ptr;  // also -0: JSON has no use for its sign
  const double magnitude = std::fabs(v);
  // The decimal exponent from the binary one, floor((b - 1) log10 2) (78913 / 2^18 = log10 2):
  // the true one or one less, which the digits' count then tells.
  int binary = 0;
  std::frexp(magnitude, &binary);
  int exponent = ((binary - 1) * 78913) >> 18;
  long long scaled = scaled_to(magnitude, digits - 1 - exponent);  // `digits` digits, or one more
  if (scaled >= static_cast<long long>(kPow10[digits])) scaled = scaled_to(magnitude, digits - 1 - ++exponent);
  if (scaled < 0) return std::to_chars(first, last, v, std::chars_format::general, digits).ptr;
  char text[24];
  int count = static_cast<int>(std::to_chars(text, text + sizeof text, scaled).ptr - text);
  while (count > 1 && text[count - 1] == '0') --count;  // %g drops trailing zeros
  char* out = first;
  if (v < 0) *out++ = '-';
  // %g's choice: the exponent form below 10^-4 and from 10^digits on.
  return exponent < -4 || exponent >= digits ? write_exponent_form(out, text, count, exponent)
                                             : write_fixed_form(out, text, count, exponent);
}

}  // namespace bopbop::api
