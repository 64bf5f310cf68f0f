// Display width of UTF-8 text, so that table columns line up when labels or
// headers hold non-ASCII characters ("±", "pomcp-α").
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace cli {

// The number of code points. Every character in our headers and in the labels
// people write takes one column; wide (CJK) and combining characters would not,
// and are not worth a Unicode table here.
std::size_t display_width(std::string_view utf8);

// text followed (pad_right) or preceded (pad_left) by spaces up to width
// columns; text already that wide is returned unchanged.
std::string pad_right(std::string_view text, std::size_t width);
std::string pad_left(std::string_view text, std::size_t width);

}  // namespace cli
