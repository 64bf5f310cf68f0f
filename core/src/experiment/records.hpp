// What the runner, the writers, the reader and the summary share about run
// records: the seed's text, a point's sweep object and the solver selection.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "labecop/config.hpp"

namespace labecop::experiment_detail {

using Json = nlohmann::ordered_json;  // keys stay in the order they are written

// 16 hex digits: how seeds and fingerprints are written (JSON numbers lose
// precision past 2^53).
std::string hex_text(std::uint64_t seed);
std::uint64_t seed_from_text(const std::string& text);  // throws Error(io)

// The sweep values of a point as a JSON object ({} without a sweep).
std::string sweep_json_of(const ExperimentConfig& point);

// Whether `--solver` (labels or names; empty = all) picks this entry.
bool selected(const SolverEntry& solver, const std::vector<std::string>& selection);

// Result files are JSON Lines when named *.jsonl, CSV otherwise.
bool is_jsonl_path(const std::string& path);

}  // namespace labecop::experiment_detail
