// JSON values from the library's documents (the registry, the run summary)
// as the CLI's tables show them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace cli {

// null as "-", strings quoted, integers exactly, other numbers with up to 10
// significant digits, arrays as "[a, b]" and objects as "{...}".
std::string scalar_text(const nlohmann::json& value);

}  // namespace cli
