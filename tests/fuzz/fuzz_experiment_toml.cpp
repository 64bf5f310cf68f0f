// Fuzz target: an experiment file through the C ABI, as `labecop-cli check`
// reads it: lbc_experiment_open_text, the overrides, lbc_experiment_check
// (which also builds each model and one planner per solver), the report and
// the effective configuration. Lines starting with "#set " (TOML comments)
// are also given to lbc_experiment_set, so --set overrides are fuzzed with the
// file they apply to. Whatever the text, every call returns a status.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "labecop/labecop.h"

namespace {

using labecop_fuzz::check_status;
using labecop_fuzz::fetch_text;

// The file's name as errors cite it; its directory is where `script = "x.lua"` is looked up,
// the shipped Lua examples (LABECOP_FUZZ_SCRIPT_DIR, set by tests/fuzz/CMakeLists.txt).
const char* experiment_name() { return LABECOP_FUZZ_SCRIPT_DIR "/fuzz.toml"; }

std::vector<std::string> override_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    if (text.compare(start, 5, "#set ") == 0)
      out.push_back(text.substr(start + 5, end - start - 5));
    start = end + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The C ABI takes NUL-terminated text; an embedded NUL would only cut the input short.
  if (std::memchr(data, 0, size) != nullptr) return -1;
  const std::string text(reinterpret_cast<const char*>(data), size);
  lbc_experiment* experiment = nullptr;
  if (check_status(lbc_experiment_open_text(&experiment, text.c_str(), experiment_name()),
                   "lbc_experiment_open_text") != LBC_OK)
    return 0;
  for (const std::string& line : override_lines(text))
    check_status(lbc_experiment_set(experiment, line.c_str()), "lbc_experiment_set");
  int n_errors = 0;
  check_status(lbc_experiment_check(experiment, &n_errors), "lbc_experiment_check");
  fetch_text([&](char* buf, std::size_t capacity, std::size_t* needed) {
    return check_status(lbc_experiment_report(experiment, buf, capacity, needed),
                        "lbc_experiment_report");
  });
  fetch_text([&](char* buf, std::size_t capacity, std::size_t* needed) {
    return check_status(lbc_experiment_effective_config(experiment, buf, capacity, needed),
                        "lbc_experiment_effective_config");
  });
  lbc_experiment_free(experiment);
  return 0;
}
