// TOML text of names and values, for the effective configuration, sweep
// labels and override citations.
#pragma once

#include <string>

#include "labecop/params.hpp"
#include "toml_tree.hpp"

namespace labecop::config_detail {

// A TOML basic string, quotes included.
std::string toml_quote(const std::string& s);
// A dotted parameter name as a TOML key ("a.b" stays dotted: nested tables).
std::string toml_key(const std::string& dotted);
// A parameter value as TOML.
std::string toml_value(const ParamValue& v);
// A tree node as one-line TOML (tables inline).
std::string node_toml(const CNode& n);

}  // namespace labecop::config_detail
