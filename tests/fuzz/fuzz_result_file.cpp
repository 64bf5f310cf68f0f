// Fuzz target: the result-file reader behind --resume (read_result_file,
// core/src/experiment/resume_reader.cpp). The first byte picks the format
// (even: JSON Lines, odd: CSV), the rest is the file. A malformed file must be
// refused with a labecop::Error, never crash or read out of bounds.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "labecop/error.hpp"
#include "labecop/experiment.hpp"

namespace {

// One file per process and format: libFuzzer's -jobs run several processes in one directory.
std::string scratch_path(bool jsonl) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/labecop_fuzz_result_" +
         std::to_string(getpid()) + (jsonl ? ".jsonl" : ".csv");
}

// Where the target puts what it read, so that the compiler keeps the reading.
volatile std::size_t observed = 0;

bool write_file(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool jsonl = data[0] % 2 == 0;
  const std::string path = scratch_path(jsonl);
  if (!write_file(path, data + 1, size - 1)) std::abort();  // the fuzzer's own failure
  try {
    const labecop::ResultFileContents contents = labecop::read_result_file(path);
    // Touch what the resume logic reads, so nothing of it is optimised away.
    std::size_t total = contents.fingerprint.size();
    for (const auto& run : contents.runs)
      total += run.point_label.size() + run.solver_label.size() + run.result.action_counts.size() +
               static_cast<std::size_t>(run.run) + static_cast<std::size_t>(run.seed);
    observed = total;
  } catch (const labecop::Error&) {
    // A refused file is the expected outcome for most inputs.
  }
  std::remove(path.c_str());
  return 0;
}
