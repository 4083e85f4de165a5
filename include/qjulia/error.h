// qjulia/error.h: the error types qjulia throws.
//
// Two tiers (STYLE.md): user errors carry a location and become exit code 2; mathematical domain
// errors (a zero quaternion's inverse, parallel look-at vectors) are thrown by the maths headers
// and mapped by whoever passed in the offending values.
#pragma once

#include <stdexcept>
#include <string>

namespace qjulia {

// A value outside an operation's domain: inverting zero, normalising a zero axis, and so on.
class MathError : public std::domain_error {
  public:
    explicit MathError(const std::string& what) : std::domain_error(what) {}
};

}  // namespace qjulia
