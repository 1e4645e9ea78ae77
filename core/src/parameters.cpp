// Parameter validation (see parameters.hpp).
#include "gsph/parameters.hpp"

#include <cmath>
#include <sstream>

#include "gsph/errors.hpp"

namespace gsph {

void checkRange(std::string_view field, double value, double min, double max) {
  if (!std::isfinite(value) || value < min || value > max) {
    std::ostringstream os;
    os.precision(10);
    os << "got " << value << ", allowed range [" << min << ", " << max << "]";
    throw InvalidArgument(std::string(field), os.str());
  }
}

ParameterValues resolveParameters(const std::vector<ParameterInfo>& table, const ParameterValues& given,
                                  std::string_view prefix) {
  ParameterValues out;
  for (const auto& [name, value] : given) {
    bool known = false;
    for (const auto& p : table) known = known || p.name == name;
    if (!known) {
      std::string allowed;
      for (const auto& p : table) allowed += (allowed.empty() ? "" : ", ") + p.name;
      throw InvalidArgument(std::string(prefix) + "." + name, "unknown parameter; allowed: " + allowed);
    }
  }
  for (const auto& p : table) {
    const auto it = given.find(p.name);
    const double v = it == given.end() ? p.defaultValue : it->second;
    const std::string field = std::string(prefix) + "." + p.name;
    checkRange(field, v, p.min, p.max);
    if (p.integer && v != std::floor(v)) throw InvalidArgument(field, "must be an integer");
    out[p.name] = v;
  }
  return out;
}

}  // namespace gsph
