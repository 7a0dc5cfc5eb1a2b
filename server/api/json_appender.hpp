#pragma once
// Appends JSON to a string by hand, for the messages made at the display rate (state frames,
// the Foxglove channels' messages): numbers at a fixed number of significant digits
// (write_significant), non-finite ones as null, keys quoted once beforehand. Nothing here allocates
// beyond the string's own growth.
#include "engine/director.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace bopbop::api {

/// `name` as a JSON string followed by ':', ready to be appended as a key.
std::string quoted_key(const std::string& name);

/// Writes finite `v` at `digits` (1 to 15) significant digits into [first, last) (24 bytes are
/// enough) and returns the end: the text printf's %.*g gives, but for the last digit where the
/// decimal value lies within a rounding error of a tie. It costs under half of to_chars' own
/// precision form, which goes through printf (bench/bench_record, docs/performance.md).
char* write_significant(char* first, char* last, double v, int digits);

/// Appends JSON to a string; numbers at a fixed number of significant digits, non-finite as null.
class JsonAppender {
 public:
  explicit JsonAppender(std::string& out) : out_(out) {}
  JsonAppender& raw(const std::string& text) {
    out_ += text;
    return *this;
  }
  JsonAppender& raw(const char* text) {
    out_ += text;
    return *this;
  }
  JsonAppender& number(double v, int digits = 6) {
    if (!std::isfinite(v)) return raw("null");
    char buffer[32];
    out_.append(buffer, write_significant(buffer, buffer + sizeof buffer, v, digits));
    return *this;
  }
  JsonAppender& integer(long v) {
    char buffer[24];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
    out_.append(buffer, end);
    return *this;
  }
  /// {"sec":s,"nsec":ns}: a Foxglove time of `ns` nanoseconds.
  JsonAppender& time(std::uint64_t ns) {
    raw("{\"sec\":").integer(static_cast<long>(ns / 1000000000u));
    return raw(",\"nsec\":").integer(static_cast<long>(ns % 1000000000u)).raw("}");
  }
  /// {"x":..,"y":..,"z":..} of a 3-vector.
  JsonAppender& xyz(const std::array<double, 3>& v) {
    raw("{\"x\":").number(v[0]).raw(",\"y\":").number(v[1]);
    return raw(",\"z\":").number(v[2]).raw("}");
  }
  JsonAppender& boolean(bool v) { return raw(v ? "true" : "false"); }
  template <std::size_t N>
  JsonAppender& array(const std::array<double, N>& values, int digits = 6) {
    out_ += '[';
    for (std::size_t i = 0; i < N; ++i) {
      if (i) out_ += ',';
      number(values[i], digits);
    }
    out_ += ']';
    return *this;
  }
  // {"name":value, ...} with the keys already quoted and followed by ':'.
  JsonAppender& by_name(const std::vector<std::string>& keys, const JointValues& values, int digits = 6) {
    out_ += '{';
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (i) out_ += ',';
      raw(keys[i]).number(values[i], digits);
    }
    out_ += '}';
    return *this;
  }

 private:
  std::string& out_;
};

}  // namespace bopbop::api
