// The summary of a finished run on stdout, as JSON, CSV or a table.
#pragma once

#include <string>
#include <vector>

#include "labecop/labecop.h"

namespace cli {

// Prints the last run's summary in format (table, json or csv); with paired,
// also the paired comparisons: a second table, a "paired" member of the JSON
// object, or a second CSV block after an empty line (docs/cli.md).
void print_summary(const lbc_experiment* experiment, const std::string& format,
                   bool paired = false);

// The last run's summary rows; their strings are borrowed from the experiment.
std::vector<lbc_result_row> result_rows(const lbc_experiment* experiment);

void print_summary_table(const lbc_experiment* experiment, const std::vector<lbc_result_row>& rows);

// The paired comparisons (lbc_experiment_paired_json's array) as a table.
void print_paired_table(const std::string& paired_json);

// Columns of a table, printed with their widths fitted to the cells.
struct Column {
  std::string header;
  std::size_t width;  // at least this many columns, more when a cell needs them
  bool right_aligned;
  std::vector<std::string> cells;
};
void print_columns(std::vector<Column> columns, std::size_t n_rows);

// x with `decimals` decimals, "-" when it is not finite.
std::string fixed(double x, int decimals);

}  // namespace cli
