// The one encoding of numbers in every JSON document labecop writes or reads
// (result files, traces, the registry, the effective configuration). JSON has
// no infinity or NaN, so: a finite number is a number; +inf and -inf are the
// strings "inf" and "-inf" (TOML's own spelling, so a value round-trips through
// both formats); NaN means "no value" and is null.
#pragma once

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace labecop {

inline nlohmann::json json_number(double x) {
  if (std::isnan(x)) return nullptr;
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

// The inverse of json_number; anything else (another string, an object) is NaN.
inline double number_from_json(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "inf" || s == "+inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace labecop
