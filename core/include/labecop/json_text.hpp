// JSON documents as text, one line each, with labecop's number format: every
// double in its shortest round-trip form (std::to_chars), so 17.0 is written
// "17" and 0.0001 "1e-04". nlohmann's own dump() writes "17.0" and, in about
// one case in a thousand, a digit more than needed; result files written by
// earlier versions must compare byte for byte with new ones, so the tree is
// walked here and nlohmann only escapes the strings. Non-finite doubles
// should be turned into values with json_number() first; any left are null.
#pragma once

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "labecop/json_number.hpp"

namespace labecop {

// The shortest text that reads back as the same finite double.
inline std::string number_text(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

namespace json_text_detail {

template <class Json>
void append_string(const std::string& s, std::string& out) {
  // Invalid UTF-8 (a stray byte in an error message) becomes U+FFFD rather
  // than an exception in the middle of a result file.
  out += Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
}

template <class Json>
void append(const Json& j, std::string& out) {
  switch (j.type()) {
    case Json::value_t::object: {
      out += '{';
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (!first) out += ',';
        first = false;
        append_string<Json>(it.key(), out);
        out += ':';
        append(it.value(), out);
      }
      out += '}';
      break;
    }
    case Json::value_t::array: {
      out += '[';
      for (std::size_t i = 0; i < j.size(); ++i) {
        if (i) out += ',';
        append(j[i], out);
      }
      out += ']';
      break;
    }
    case Json::value_t::number_float: {
      const double x = j.template get<double>();
      out += std::isfinite(x) ? number_text(x) : std::string("null");
      break;
    }
    case Json::value_t::string:
      append_string<Json>(j.template get_ref<const std::string&>(), out);
      break;
    default:  // null, booleans and integers: nlohmann's text is already ours
      out += j.dump();
  }
}

}  // namespace json_text_detail

// One line of JSON (no newline), keys in the order of the value.
template <class Json>
std::string json_text(const Json& j) {
  std::string out;
  json_text_detail::append(j, out);
  return out;
}

}  // namespace labecop
