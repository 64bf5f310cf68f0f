// Collecting and wording configuration problems.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "labecop/config.hpp"
#include "toml_tree.hpp"

namespace labecop::config_detail {

// The problems of one check: each reported once (sweep points repeat the
// file's errors), at most kMaxConfigErrors.
class Diags {
 public:
  void add(const Loc& loc, const std::string& message);
  void add(Diagnostic d);
  std::size_t count() const { return list_.size(); }
  std::vector<Diagnostic>& list() { return list_; }
  bool truncated() const { return truncated_; }

 private:
  std::vector<Diagnostic> list_;
  std::set<std::string> seen_;
  bool truncated_ = false;
};

// File positions in file order (toml++ iterates keys alphabetically), then
// the override problems in the order the overrides were given.
void sort_diagnostics(std::vector<Diagnostic>& list);

// The diagnostics' texts, one a line.
std::string joined_texts(const std::vector<Diagnostic>& list);

// "a, b, c", or "(none)".
std::string quoted_list(const std::vector<std::string>& names);

}  // namespace labecop::config_detail
