// A number in a printf format ("%.3g", "%g", ...) as a string, for messages, notes and tables.
#pragma once
#include <cstdio>
#include <string>

namespace gsph {

inline std::string formatNumber(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace gsph
