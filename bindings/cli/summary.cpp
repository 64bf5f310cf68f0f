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

void print_summary(const lbc_experiment* e, const std::string& format) {
  if (format == "json") {
    std::string text;
    if (read_text([e](char* b, std::size_t c,
                      std::size_t* n) { return lbc_experiment_summary_json(e, b, c, n); },
                  text) == LBC_OK)
      std::printf("%s\n", text.c_str());
  } else if (format == "csv") {
    print_summary_csv(result_rows(e));
  } else {
    print_summary_table(e, result_rows(e));
  }
}

}  // namespace cli
