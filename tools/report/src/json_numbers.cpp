#include "flip/report/json_numbers.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace flip::report {

nlohmann::json jsonNumber(double value) {
  if (!std::isfinite(value)) return nullptr;
  if (value == std::floor(value) && std::abs(value) < 9e15) {
    return static_cast<long long>(value);  // counts and ids stay integers
  }
  // 7 significant digits: nlohmann prints the shortest text that reads back as the double.
  char text[32];
  std::snprintf(text, sizeof text, "%.7g", value);
  return std::strtod(text, nullptr);
}

nlohmann::json numberArray(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(jsonNumber(v));
  return out;
}

}  // namespace flip::report
