#include "json_text.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <string>
#include <vector>

namespace cli {

std::string scalar_text(const nlohmann::json& value) {
  using Type = nlohmann::json::value_t;
  switch (value.type()) {
    case Type::null:
      return "-";
    case Type::boolean:
      return value.get<bool>() ? "true" : "false";
    case Type::number_integer:
      return fmt::format("{}", value.get<std::int64_t>());
    case Type::number_unsigned:
      return fmt::format("{}", value.get<std::uint64_t>());
    case Type::number_float:
      return fmt::format("{:.10g}", value.get<double>());
    case Type::string:
      return fmt::format("\"{}\"", value.get_ref<const std::string&>());
    case Type::array: {
      std::string out = "[";
      for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + scalar_text(value[i]);
      return out + "]";
    }
    default:
      return "{...}";
  }
}

}  // namespace cli
