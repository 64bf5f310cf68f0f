// The per-step trace file (docs/traces.md): JSON Lines, a trace_meta record
// per session, then the step records of each run as it finishes.
#pragma once

#include <fstream>
#include <string>

#include "labecop/experiment.hpp"

namespace labecop::experiment_detail {

class TraceWriter {
 public:
  // Appends when resuming; writes the trace_meta record of `model`.
  TraceWriter(const std::string& path, bool append, const ExperimentPlan& plan, const Model& model,
              std::size_t belief_rows);
  // Writes records made by trace_records_json; throws Error(io) on failure.
  void write(const std::string& records);

 private:
  std::ofstream out_;
};

}  // namespace labecop::experiment_detail
