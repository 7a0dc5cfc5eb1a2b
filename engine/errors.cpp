#include "errors.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bopbop {

std::string range_text(const Range& range, std::string_view unit) {
  std::ostringstream out;
  out << "between " << range.min << " and " << range.max;
  if (!unit.empty()) out << " " << unit;
  return out.str();
}

double check_range(const std::string& field, double value, const Range& range, std::string_view unit) {
  if (std::isfinite(value) && range.contains(value)) return value;
  std::ostringstream out;
  out << field << " must be " << range_text(range, unit) << ", got " << value;
  throw ParameterError(field, out.str());
}

std::optional<double> parse_number(std::string_view text) {
  // strtod skips leading white space and reads "inf" and "nan": both are refused here.
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  const std::string copy(text);  // strtod needs a terminated string
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size() || errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace bopbop
