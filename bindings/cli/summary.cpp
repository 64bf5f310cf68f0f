#include "summary.hpp"

#include <cstdio>

#include "abi_text.hpp"

namespace cli {

std::vector<lbc_result_row> result_rows(const lbc_experiment* e) {
  std::size_t count = 0;
  if (lbc_experiment_result_count(e, &count) != LBC_OK) return {};
  std::vector<lbc_result_row> rows(count);
  for (std::size_t i = 0; i < count; ++i) {
    lbc_result_row_init(&rows[i], sizeof rows[i]);
    lbc_experiment_result(e, i, &rows[i]);
  }
  return rows;
}

namespace {

// The text of one of the ABI's buffer functions, then `end`; nothing when it
// fails (the run's own status has been reported already).
template <class BufferFn>
void print_text(BufferFn fn, const char* end) {
  std::string text;
  if (read_text(fn, text) == LBC_OK) std::printf("%s%s", text.c_str(), end);
}

}  // namespace

void print_summary(const lbc_experiment* e, const std::string& format) {
  if (format == "json") {
    // The JSON is one line without its newline; the CSV's lines end in one.
    print_text([e](char* b, std::size_t c,
                   std::size_t* n) { return lbc_experiment_summary_json(e, b, c, n); },
               "\n");
  } else if (format == "csv") {
    print_text([e](char* b, std::size_t c,
                   std::size_t* n) { return lbc_experiment_summary_csv(e, b, c, n); },
               "");
  } else {
    print_summary_table(e, result_rows(e));
  }
}

}  // namespace cli
