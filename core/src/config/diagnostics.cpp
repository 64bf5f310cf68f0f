// Diagnostics: their text, the collector, excerpts under each line, and the
// "did you mean" suggestions.
#include "diagnostics.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <sstream>

#include "labecop/error.hpp"

namespace labecop {

namespace config_detail {

void Diags::add(const Loc& loc, const std::string& message) {
  Diagnostic d;
  if (loc.file) d.file = *loc.file;
  d.line = loc.line;
  d.column = loc.column;
  d.origin = loc.origin;
  d.message = message;
  add(std::move(d));
}

void Diags::add(Diagnostic d) {
  std::string key = d.text();
  // Once the list is full, a new problem only marks it truncated: a file of
  // millions of bad keys must not keep millions of messages.
  if (list_.size() >= kMaxConfigErrors) {
    if (!seen_.count(key)) truncated_ = true;
    return;
  }
  if (!seen_.insert(std::move(key)).second) return;
  list_.push_back(std::move(d));
}

void sort_diagnostics(std::vector<Diagnostic>& list) {
  std::stable_sort(list.begin(), list.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const bool a_file = a.origin.empty(), b_file = b.origin.empty();
    if (a_file != b_file) return a_file;
    if (!a_file) return false;
    if (a.file != b.file) return a.file < b.file;
    if (a.line != b.line) return a.line < b.line;
    return a.column < b.column;
  });
}

std::string joined_texts(const std::vector<Diagnostic>& list) {
  std::string out;
  for (const auto& d : list) {
    if (!out.empty()) out += '\n';
    out += d.text();
  }
  return out;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

}  // namespace config_detail

std::string Diagnostic::text() const {
  std::string where;
  if (!origin.empty()) {
    where = origin;
  } else {
    where = file.empty() ? "<input>" : file;
    if (line > 0) {
      where += ':';
      where += std::to_string(line);
      where += ':';
      where += std::to_string(column);
    }
  }
  return where + ": error: " + message;
}

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    lines.push_back(l);
  }
  return lines;
}

// The source line and a caret under the column (tabs kept, so the caret lines
// up). A long line (a hostile key of 100 KB) is cut to a window around the column.
std::string excerpt(const std::string& line, int column) {
  constexpr std::size_t kBefore = 60, kAfter = 20;
  std::size_t at = column > 0 ? static_cast<std::size_t>(column - 1) : 0;
  std::string src = line;
  if (line.size() > kBefore + kAfter + 1) {
    const std::size_t from = at > kBefore ? at - kBefore : 0;
    src = (from > 0 ? "..." : "") + line.substr(from, at - from + kAfter) +
          (at + kAfter < line.size() ? "..." : "");
    at = at - from + (from > 0 ? 3 : 0);
  }
  std::string out = "    " + src + "\n    ";
  for (std::size_t i = 0; i < at && i < src.size(); ++i) out += src[i] == '\t' ? '\t' : ' ';
  return out + "^\n";
}

}  // namespace

std::string ConfigCheck::render(bool excerpts) const {
  const std::vector<std::string> lines =
      excerpts && !source_text.empty() ? lines_of(source_text) : std::vector<std::string>{};
  std::string out;
  for (const auto& d : diagnostics) {
    out += d.text() + "\n";
    if (excerpts && d.origin.empty() && d.file == source_path && d.line > 0 &&
        static_cast<std::size_t>(d.line) <= lines.size())
      out += excerpt(lines[static_cast<std::size_t>(d.line - 1)], d.column);
  }
  if (truncated) out += "(more errors not shown; fix these first)\n";
  return out;
}

void throw_config_error(const ConfigCheck& check) {
  std::string message = config_detail::joined_texts(check.diagnostics);
  if (check.truncated) message += "\n(more errors not shown)";
  if (check.diagnostics.empty()) throw Error(ErrorCode::config, "invalid configuration");
  const Diagnostic& first = check.diagnostics.front();
  throw Error(ErrorCode::config, message, first.origin.empty() ? first.file : first.origin,
              first.line, first.column);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  // Optimal string alignment: a swap of two neighbours ("clmap") costs one edit.
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [m, &d](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      at(i, j) = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        at(i, j) = std::min(at(i, j), at(i - 2, j - 2) + 1);
    }
  return at(n, m);
}

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

std::optional<std::string> closest_name(const std::string& word,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  const std::string w = lower(word);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(w, lower(c));
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // A typo changes a few characters; beyond a third of the word it is another word.
  const std::size_t limit = std::max<std::size_t>(1, word.size() / 3);
  if (!best || best_distance > limit || best_distance >= word.size()) return std::nullopt;
  return best;
}

}  // namespace labecop
