// How deeply a TOML text nests, measured before toml++ parses it. toml++
// builds dotted keys and table headers recursively without a limit (a
// 100 KB line `a.a.a…a = 1` overflows the stack), so a text nested deeper
// than kMaxTomlDepth is refused here, with the position where it got too deep.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace labecop::config_detail {

// Each table header part, dotted-key part, array and inline table is one
// level; `[[solver]] discretisation.width = 1.0` is 3 deep. The deepest key of
// the schema is 4 deep; 64 leaves room for free-form script parameters while
// keeping every recursive walk of the tree short (docs/toml-reference.md §Limits).
inline constexpr int kMaxTomlDepth = 64;

struct TextPosition {
  int line = 0;
  int column = 0;  // 1-based, in characters
};

// The position of the first key or value deeper than `limit` levels in `text`,
// or nullopt. Linear in the text; malformed TOML is left to the parser.
std::optional<TextPosition> find_excess_nesting(std::string_view text, int limit = kMaxTomlDepth);

// "<subject> nested deeper than 64 levels (...)", e.g. subject "this key is".
std::string nested_too_deep(const std::string& subject);

}  // namespace labecop::config_detail
