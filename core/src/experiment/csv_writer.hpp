// Result files in CSV: a header row, then one row per run; the meta and
// summary records are JSON on comment lines ("# meta {...}", "# summary {...}").
#pragma once

#include <string>
#include <vector>

#include "result_writer.hpp"

namespace labecop::experiment_detail {

// The columns of a run row, in order.
const std::vector<std::string>& csv_columns();

class CsvWriter final : public ResultWriter {
 public:
  CsvWriter(const std::string& path, bool append)
      : ResultWriter(path, append), need_header_(!had_content()) {}
  void meta(const Json& record) override;
  void run(const RunRecord& record) override;
  void summary(const Json& record) override;

 private:
  bool need_header_;
};

}  // namespace labecop::experiment_detail
