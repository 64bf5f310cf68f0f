// A small JSON writer and reader for result files, the registry listing and
// summaries. Only what labecop writes and reads back (JSON Lines on --resume)
// is needed, so this stays tiny and avoids an external JSON dependency.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace labecop {

// Streams JSON into a string. Commas and nesting are tracked, so callers write
// key(...) / value(...) pairs in order. Non-finite doubles become null (JSON
// has no NaN or infinity); doubles keep enough digits to round-trip.
class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);
  JsonWriter& value(double x);
  JsonWriter& value(std::int64_t x);
  JsonWriter& value(std::uint64_t x);
  JsonWriter& value(int x) { return value(static_cast<std::int64_t>(x)); }
  JsonWriter& value(bool x);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& null();
  // Inserts already-encoded JSON text as one value.
  JsonWriter& raw(std::string_view json);

  const std::string& str() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  void before_value();
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written yet
  bool after_key_ = false;
};

// The JSON text of one string, quotes included.
std::string json_quote(std::string_view s);
// (The number text once declared here as json_number(double) is private to
// json.cpp now: the same name in labecop/json_number.hpp returns a JSON value,
// and two functions of one signature in one namespace break the link.)

// A parsed JSON value. Objects keep their key order.
struct JsonValue {
  enum class Kind { null, boolean, number, string, array, object };
  Kind kind = Kind::null;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> items;
  std::vector<std::pair<std::string, JsonValue>> members;

  bool is_null() const { return kind == Kind::null; }
  bool is_number() const { return kind == Kind::number; }
  bool is_string() const { return kind == Kind::string; }
  bool is_object() const { return kind == Kind::object; }
  bool is_array() const { return kind == Kind::array; }
  // The member `name` of an object, or nullptr.
  const JsonValue* find(std::string_view name) const;
};

// Parses one JSON document; throws Error(invalid) naming the offset of a syntax error.
JsonValue parse_json(std::string_view text);

}  // namespace labecop
