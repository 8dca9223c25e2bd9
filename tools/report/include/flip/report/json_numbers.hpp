// Numbers for the page's JSON: NaN and infinities become null (JSON has neither), integers stay
// integers, other values keep 7 significant digits (a third of the text of full doubles).
#pragma once

#include <nlohmann/json.hpp>

#include <vector>

namespace flip::report {

nlohmann::json jsonNumber(double value);
nlohmann::json numberArray(const std::vector<double>& values);

}  // namespace flip::report
