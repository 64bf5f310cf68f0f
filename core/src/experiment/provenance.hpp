// Where a result file came from: the meta record that opens every session
// (version, git, compiler, host, the command, the effective configuration and
// its fingerprint), so a number in a result file can be traced to its source.
#pragma once

#include <cstdint>
#include <string>

#include "labecop/experiment.hpp"
#include "records.hpp"

namespace labecop::experiment_detail {

struct SessionFacts {
  std::int64_t cpus = 1;
  std::int64_t threads = 1;
  bool resumed = false;  // the file already held runs that this session keeps
  std::string fingerprint;
  bool partial = false;  // the session ran a share: shard, run range or points
};

Json meta_record(const ExperimentPlan& plan, const RunOptions& options, const SessionFacts& facts);

}  // namespace labecop::experiment_detail
