// Result files in JSON Lines: one JSON object per line, tagged by "type"
// (meta, run, summary).
#pragma once

#include "result_writer.hpp"

namespace labecop::experiment_detail {

// The {"type":"run", ...} object of one run.
Json run_record_object(const RunRecord& record);

class JsonlWriter final : public ResultWriter {
 public:
  JsonlWriter(const std::string& path, bool append) : ResultWriter(path, append) {}
  void meta(const Json& record) override;
  void run(const RunRecord& record) override;
  void summary(const Json& record) override;
};

}  // namespace labecop::experiment_detail
