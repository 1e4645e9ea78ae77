// Declared parameters (name, default, range, unit, doc) and their validation. Scenes publish a
// table of these so that specs, CLI help and the service's listings share one source.
#pragma once
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace gsph {

struct ParameterInfo {
  std::string name;
  double defaultValue;
  double min, max;  // closed range
  std::string unit;
  std::string doc;
  bool integer = false;
};

using ParameterValues = std::map<std::string, double>;

// Defaults filled in; throws InvalidArgument("<prefix>.<name>", ...) for an unknown name, NaN,
// a value outside [min, max] or a non-integer where an integer is required.
ParameterValues resolveParameters(const std::vector<ParameterInfo>& table, const ParameterValues& given,
                                  std::string_view prefix);

// Checks one scalar: finite and in [min, max].
void checkRange(std::string_view field, double value, double min, double max);

}  // namespace gsph
