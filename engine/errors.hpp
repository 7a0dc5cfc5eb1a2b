#pragma once
// Every error the engine throws, and the one range check and number parser that word the refusals
// of a value the same way everywhere: the engine, the command line and the REST API.
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bopbop {

/// A closed interval of accepted values [min, max], in the unit of the quantity it bounds.
struct Range {
  double min, max;
  /// True when min <= v <= max (false for NaN).
  bool contains(double v) const { return v >= min && v <= max; }
};

/// A refused parameter: names the field (as in the JSON, or the flag) and says the accepted range.
class ParameterError : public std::invalid_argument {
 public:
  /// `message` is the whole sentence a user reads; `field` is what it refuses.
  ParameterError(std::string field, const std::string& message)
      : std::invalid_argument(message), field_(std::move(field)) {}
  /// The refused field: "step_period", "zmp_schedule[2].x", "speed"... ("" for a whole body).
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// A well-formed gait with no periodic solution, or whose trunk leaves its joint limits.
class InfeasibleGait : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A model file that cannot be read or is not what BopBop needs (a URDF that is not BopBop, a
/// human gait table with a bad line), or a body the leg motion cannot be built for: the message
/// starts with the path and names every missing or bad item.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A command posted to the Director when its mailbox is full (a server answers 503).
class MailboxFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "between 0.5 and 1.2 s" (no trailing space for a unitless range).
std::string range_text(const Range& range, std::string_view unit);

/// Returns `value` when it is finite and inside `range`.
/// @throws ParameterError naming `field`: "<field> must be between <min> and <max> <unit>, got <value>".
double check_range(const std::string& field, double value, const Range& range, std::string_view unit);

/// The whole of `text` as a finite number ("0.75", "-1e-3", " 2" is refused): nullopt for an
/// empty text, trailing characters, inf, nan, or a value past a double's range. Throws nothing
/// of its own: the caller words the refusal.
std::optional<double> parse_number(std::string_view text);

}  // namespace bopbop
