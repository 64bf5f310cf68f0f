// The summary of a finished run on stdout, as JSON, CSV or a table.
#pragma once

#include <string>
#include <vector>

#include "labecop/labecop.h"

namespace cli {

// Prints the last run's summary in format (table, json or csv).
void print_summary(const lbc_experiment* experiment, const std::string& format);

// The last run's summary rows; their strings are borrowed from the experiment.
std::vector<lbc_result_row> result_rows(const lbc_experiment* experiment);

void print_summary_table(const lbc_experiment* experiment, const std::vector<lbc_result_row>& rows);

}  // namespace cli
