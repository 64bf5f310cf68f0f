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

// The summary object with a "paired" member holding the paired comparisons,
// spliced in as text so every number keeps the library's form.
void print_json_with_paired(const lbc_experiment* e) {
  std::string summary, paired;
  if (read_text([e](char* b, std::size_t c,
                    std::size_t* n) { return lbc_experiment_summary_json(e, b, c, n); },
                summary) != LBC_OK ||
      read_text([e](char* b, std::size_t c,
                    std::size_t* n) { return lbc_experiment_paired_json(e, b, c, n); },
                paired) != LBC_OK ||
      summary.empty() || summary.back() != '}')
    return;
  summary.pop_back();
  std::printf("%s,\"paired\":%s}\n", summary.c_str(), paired.c_str());
}

}  // namespace

void print_summary(const lbc_experiment* e, const std::string& format, bool paired) {
  if (format == "json") {
    // The JSON is one line without its newline; the CSV's lines end in one.
    if (paired) return print_json_with_paired(e);
    print_text([e](char* b, std::size_t c,
                   std::size_t* n) { return lbc_experiment_summary_json(e, b, c, n); },
               "\n");
  } else if (format == "csv") {
    print_text([e](char* b, std::size_t c,
                   std::size_t* n) { return lbc_experiment_summary_csv(e, b, c, n); },
               "");
    if (paired) std::printf("\n");
    if (paired)
      print_text([e](char* b, std::size_t c,
                     std::size_t* n) { return lbc_experiment_paired_csv(e, b, c, n); },
                 "");
  } else {
    print_summary_table(e, result_rows(e));
    std::string text;
    if (paired && read_text([e](char* b, std::size_t c,
                                std::size_t* n) { return lbc_experiment_paired_json(e, b, c, n); },
                            text) == LBC_OK)
      print_paired_table(text);
  }
}

}  // namespace cli
