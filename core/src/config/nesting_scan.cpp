// A lexical pass over TOML text that tracks only nesting: keys, table
// headers, arrays and inline tables, skipping strings and comments.
#include "nesting_scan.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace labecop::config_detail {

namespace {

bool is_bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

class NestingScanner {
 public:
  NestingScanner(std::string_view text, int limit) : s_(text), limit_(limit) {}

  std::optional<TextPosition> run() {
    while (i_ < s_.size() && !excess_) {
      const char c = s_[i_];
      if (c == '\n') {
        newline();
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++i_;
      } else if (c == '#') {
        while (i_ < s_.size() && s_[i_] != '\n') ++i_;
      } else if (in_key_) {
        key_char(c);
      } else {
        value_char(c);
      }
    }
    return excess_;
  }

 private:
  // An open array ('[': its items are at `depth`) or inline table ('{': the
  // table is at `depth`, its keys below it).
  struct Open {
    char kind;
    int depth;
  };

  void newline() {
    ++i_;
    ++line_;
    line_start_ = i_;
    if (open_.empty()) start_key(header_depth_);
  }

  void start_key(int table_depth) {
    in_key_ = true;
    base_ = table_depth;
    parts_ = 0;
  }

  // One more part of the key being read, at the current position.
  void key_part() {
    ++parts_;
    check(base_ + parts_);
  }

  void check(int depth) {
    if (depth <= limit_ || excess_) return;
    int column = 1;
    for (std::size_t k = line_start_; k < i_; ++k)
      if ((static_cast<unsigned char>(s_[k]) & 0xC0) != 0x80) ++column;  // not a UTF-8 tail
    excess_ = TextPosition{line_, column};
  }

  void key_char(char c) {
    if (c == '[' && open_.empty() && parts_ == 0) {
      header();
    } else if (c == '"' || c == '\'') {
      key_part();
      skip_string();
    } else if (is_bare_key_char(c)) {
      key_part();
      while (i_ < s_.size() && is_bare_key_char(s_[i_])) ++i_;
    } else if (c == '=') {
      ++i_;
      in_key_ = false;
      value_depth_ = base_ + (parts_ == 0 ? 1 : parts_);
    } else if (c == '}') {
      close('{');
    } else {
      if (c == ',') parts_ = 0;
      ++i_;  // '.', or a character the parser will report
    }
  }

  // `[a.b]` is a table 2 deep; `[[a.b]]` an array 2 deep whose element is 3.
  void header() {
    const bool array = i_ + 1 < s_.size() && s_[i_ + 1] == '[';
    i_ += array ? 2 : 1;
    base_ = 0;
    parts_ = 0;
    while (i_ < s_.size() && s_[i_] != ']' && s_[i_] != '\n' && !excess_) {
      const char c = s_[i_];
      if (c == '"' || c == '\'') {
        key_part();
        skip_string();
      } else if (is_bare_key_char(c)) {
        key_part();
        while (i_ < s_.size() && is_bare_key_char(s_[i_])) ++i_;
      } else {
        ++i_;
      }
    }
    if (array) key_part();
    header_depth_ = parts_;
    while (i_ < s_.size() && s_[i_] == ']') ++i_;
    start_key(header_depth_);
  }

  void value_char(char c) {
    if (c == '"' || c == '\'') {
      skip_string();
    } else if (c == '[') {
      ++value_depth_;
      check(value_depth_);
      open_.push_back({'[', value_depth_});
      ++i_;
    } else if (c == '{') {
      open_.push_back({'{', value_depth_});
      ++i_;
      start_key(value_depth_);
    } else if (c == ',') {
      ++i_;
      if (!open_.empty() && open_.back().kind == '[') value_depth_ = open_.back().depth;
      if (!open_.empty() && open_.back().kind == '{') start_key(open_.back().depth);
    } else if (c == ']') {
      close('[');
    } else if (c == '}') {
      close('{');
    } else {
      ++i_;
    }
  }

  // The end of an array or inline table, which is then a whole value.
  void close(char kind) {
    ++i_;
    if (open_.empty() || open_.back().kind != kind) return;  // the parser reports it
    value_depth_ = open_.back().depth - (kind == '[' ? 1 : 0);
    open_.pop_back();
    in_key_ = false;
  }

  // A basic or literal string, single- or multi-line, from its opening quote.
  void skip_string() {
    const char quote = s_[i_];
    const std::string_view triple = quote == '"' ? "\"\"\"" : "'''";
    const bool multi = s_.compare(i_, 3, triple) == 0;
    i_ += multi ? 3 : 1;
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '\\' && quote == '"') {
        i_ += 2;
      } else if (c == quote && (!multi || s_.compare(i_, 3, triple) == 0)) {
        i_ += multi ? 3 : 1;
        while (multi && i_ < s_.size() && s_[i_] == quote) ++i_;  // """a"""" ends on the last
        return;
      } else if (c == '\n') {
        if (!multi) return;  // unterminated: the parser reports it
        ++line_;
        line_start_ = ++i_;
      } else {
        ++i_;
      }
    }
  }

  std::string_view s_;
  int limit_;
  std::size_t i_ = 0;
  int line_ = 1;
  std::size_t line_start_ = 0;
  bool in_key_ = true;
  int base_ = 0;          // depth of the table whose key is being read
  int parts_ = 0;         // parts of that key so far
  int value_depth_ = 0;   // depth of the value being read
  int header_depth_ = 0;  // depth of the table the last header opened
  std::vector<Open> open_;
  std::optional<TextPosition> excess_;
};

}  // namespace

std::optional<TextPosition> find_excess_nesting(std::string_view text, int limit) {
  return NestingScanner(text, limit).run();
}

std::string nested_too_deep(const std::string& subject) {
  return subject + " nested deeper than " + std::to_string(kMaxTomlDepth) +
         " levels (each table, dotted-key part, array and inline table is one level)";
}

}  // namespace labecop::config_detail
