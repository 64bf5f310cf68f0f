// The JSON form of a tree node (a sweep point's values in result files).
#pragma once

#include <nlohmann/json.hpp>

#include "toml_tree.hpp"

namespace labecop::config_detail {

// Tables keep their key order; ±inf and NaN as labecop/json_number.hpp encodes them.
nlohmann::ordered_json node_json(const CNode& n);

}  // namespace labecop::config_detail
