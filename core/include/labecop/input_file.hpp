// Reading the files a user names (experiment files, Lua scripts). Only regular
// files under a size cap are read, so a directory, a device, a FIFO or a huge
// file is refused with its path and the reason instead of being read until
// memory runs out (docs/toml-reference.md §Limits).
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace labecop {

// What kind of file is read, for messages, and its size cap.
struct InputFileKind {
  const char* what;  // "experiment file", "Lua script"
  std::size_t max_bytes;
};

// An experiment file is a few KiB. Parsing and checking take about a second
// per MiB of keys, so 1 MiB keeps the worst accepted file near a second.
inline constexpr InputFileKind kExperimentFile{"experiment file", std::size_t{1} << 20};
// A script may carry data tables (maps, lookup grids); 4 MiB of Lua source
// compiles in a fraction of a second.
inline constexpr InputFileKind kScriptFile{"Lua script", std::size_t{4} << 20};

// Why `path` cannot be read as a `kind` ("it is a directory", "it has N bytes;
// ... are limited to M"), or nullopt when it is a regular file under the cap.
// `missing` is set when the path does not exist.
std::optional<std::string> input_file_problem(const std::string& path, const InputFileKind& kind,
                                              bool* missing = nullptr);

// The whole file. Throws Error(not_found) when it does not exist and
// Error(io) when it is not a regular file, exceeds the cap or cannot be read;
// every message names the path and the kind of file.
std::string read_input_file(const std::string& path, const InputFileKind& kind);

}  // namespace labecop
