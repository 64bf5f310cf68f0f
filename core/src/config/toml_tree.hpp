// The loader's own tree of a TOML document. The file is parsed with toml++
// once and turned into this tree, which keeps every node's position;
// overrides and sweep values are written into copies of it, and each copy is
// checked against the schema. Keeping our own tree avoids toml++'s rule that
// copied nodes lose their source positions, and keeps toml++ in toml_tree.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace labecop::config_detail {

// Where a node came from: a file position, or an override's citation.
struct Loc {
  std::shared_ptr<const std::string> file;
  int line = 0;
  int column = 0;
  std::string origin;  // set for values that came from an override
};

struct CEntry;

struct CNode {
  enum class Kind { table, array, string, integer, real, boolean, other };
  Kind kind = Kind::table;
  Loc loc;
  std::string str;  // string value, or the TOML type name of `other`
  std::int64_t integer = 0;
  double real = 0.0;
  bool boolean = false;
  std::vector<CEntry> entries;  // table, in file order
  std::vector<CNode> items;     // array

  const CEntry* find(const std::string& key) const;
  CEntry* find(const std::string& key);
  bool is_number() const { return kind == Kind::integer || kind == Kind::real; }
  double number() const { return kind == Kind::integer ? static_cast<double>(integer) : real; }
};

struct CEntry {
  std::string key;
  Loc key_loc;
  CNode value;
};

// "a table", "an integer", ...: the node's type in an error message.
std::string type_phrase(const CNode& n);

// Gives `n` and everything below it the position `loc` (an override's value).
void set_loc_recursive(CNode& n, const Loc& loc);

// A TOML syntax error, at its position.
struct TomlSyntaxError {
  Loc loc;
  std::string description;
};

// Parses a whole TOML document whose nodes cite `file`; throws TomlSyntaxError,
// also for a document nested deeper than kMaxTomlDepth (nesting_scan.hpp).
CNode parse_toml_document(const std::string& text, const std::shared_ptr<const std::string>& file);

// Parses one TOML value ("30", "[1, 2]", "{ kind = \"grid\" }"); nullopt when
// the text is not a TOML value; throws Error(invalid) when it nests deeper than
// kMaxTomlDepth (nesting_scan.hpp).
std::optional<CNode> parse_toml_value(const std::string& text);

}  // namespace labecop::config_detail
