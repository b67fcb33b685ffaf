#pragma once
/// The one error type for a parameter that fails validation: it names the field, the value
/// and what is allowed, so that every layer (library, configuration, CLI) can report it
/// without re-deriving the message.

#include <stdexcept>
#include <string>
#include <utility>

namespace heliotrope {

class ParameterError : public std::invalid_argument {
 public:
  /// `field`: the parameter's name as the user writes it (e.g. "beta_deg");
  /// `value`: the offending value as text; `allowed`: what is allowed, as text.
  ParameterError(std::string field, std::string value, std::string allowed)
      : std::invalid_argument(field + " = " + value + " is not allowed: " + allowed),
        field_(std::move(field)),
        value_(std::move(value)),
        allowed_(std::move(allowed)) {}

  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& allowed() const { return allowed_; }

 private:
  std::string field_;
  std::string value_;
  std::string allowed_;
};

}  // namespace heliotrope
