// Writing values into the tree by dotted path: overrides and sweep points.
#pragma once

#include <string>

#include "diagnostics.hpp"
#include "labecop/config.hpp"
#include "toml_tree.hpp"

namespace labecop::config_detail {

// Writes `value` at dotted `key` in `root` (`solver.<label>.x` finds the
// [[solver]] entry by label, or by name); the new entries cite `origin`.
// Returns an error text, or "".
std::string assign(CNode& root, const std::string& key, CNode value, const Loc& origin);

// Applies one override; a key that cannot be assigned becomes a diagnostic
// citing the override.
void apply_override(CNode& root, const Override& o, Diags& diags);

}  // namespace labecop::config_detail
