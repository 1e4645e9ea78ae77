// Errors raised before any work starts; each names the offending field.
#pragma once
#include <stdexcept>
#include <string>

namespace gsph {

// A parameter is missing, unknown, NaN or outside its allowed range.
class InvalidArgument : public std::invalid_argument {
 public:
  InvalidArgument(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// A request exceeds a configured limit (particles, run time, queue length).
class ResourceExhausted : public std::runtime_error {
 public:
  ResourceExhausted(std::string field, const std::string& message)
      : std::runtime_error(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

}  // namespace gsph
