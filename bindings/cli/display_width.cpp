#include "display_width.hpp"

namespace cli {

std::size_t display_width(std::string_view utf8) {
  std::size_t code_points = 0;
  for (const char c : utf8)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++code_points;  // not a continuation byte
  return code_points;
}

namespace {

std::string spaces_to(std::string_view text, std::size_t width) {
  const std::size_t used = display_width(text);
  return std::string(used < width ? width - used : 0, ' ');
}

}  // namespace

std::string pad_right(std::string_view text, std::size_t width) {
  return std::string(text) + spaces_to(text, width);
}

std::string pad_left(std::string_view text, std::size_t width) {
  return spaces_to(text, width) + std::string(text);
}

}  // namespace cli
