// write_significant against printf's %.*g, the reference it stands in for: the same text, but for
// a last digit rounded the other way, over values of every magnitude the frames carry and beyond.
#include "api/json_appender.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

namespace {

std::string significant(double v, int digits) {
  char buffer[32];
  return std::string(buffer, bopbop::api::write_significant(buffer, buffer + sizeof buffer, v, digits));
}

std::string printf_g(double v, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

TEST(WriteSignificant, WritesPrintfsTextButForTheLastDigitOfATie) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  int ties = 0;
  for (int digits : {6, 9}) {
    for (int i = 0; i < 200000; ++i) {
      const double v = mantissa(random) * std::pow(10.0, exponent(random));
      const std::string ours = significant(v, digits), theirs = printf_g(v, digits);
      if (ours == theirs) continue;
      // Else one unit of the last digit apart, and v within a rounding error of the tie between them.
      const double a = std::strtod(ours.c_str(), nullptr), b = std::strtod(theirs.c_str(), nullptr);
      const double tie = 0.5 * (a + b);
      ASSERT_LE(std::fabs(v - tie), 1e-9 * std::fabs(v)) << v << ": " << ours << " against " << theirs;
      ++ties;
    }
  }
  EXPECT_LT(ties, 100);
}

TEST(WriteSignificant, KeepsNoMoreDigitsThanAsked) {
  EXPECT_EQ(significant(0.1234567891, 6), "0.123457");
  EXPECT_EQ(significant(-5.4e-09, 6), "-5.4e-09");
  EXPECT_EQ(significant(4.0, 9), "4");
  EXPECT_EQ(significant(21.3, 6), "21.3");
  EXPECT_EQ(significant(0.0, 6), "0");
  EXPECT_EQ(significant(1.0 / 3.0, 9), "0.333333333");
  EXPECT_EQ(significant(123456789.0, 6), "1.23457e+08");
  EXPECT_EQ(significant(9.9999996, 6), "10");
  EXPECT_EQ(significant(0.00012, 6), "0.00012");
  EXPECT_EQ(significant(0.000012, 6), "1.2e-05");
  EXPECT_EQ(significant(1200.0, 6), "1200");
  EXPECT_EQ(significant(5e-324, 6), printf_g(5e-324, 6));  // beyond the table: printf's own form
}

}  // namespace
