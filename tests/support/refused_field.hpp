#pragma once
// The field a refusal names: what the tests of a checker compare against the field they spoiled.
#include "engine/errors.hpp"

#include <string>

namespace bopbop::test_support {

/// The field of the ParameterError that `f` throws, "" when it throws none.
template <class F>
std::string refused_field(F f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.field();
  }
  return "";
}

}  // namespace bopbop::test_support
