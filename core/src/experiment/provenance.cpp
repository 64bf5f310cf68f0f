#include "provenance.hpp"

#include <ctime>

#include "labecop/json_text.hpp"
#include "labecop/version.hpp"
#include "summary.hpp"

namespace labecop {

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

std::string config_fingerprint(const ExperimentPlan& plan) {
  ExperimentPlan copy;
  copy.base = plan.base;
  copy.sweep = plan.sweep;
  copy.base.source.clear();
  copy.base.experiment.runs = 0;
  copy.base.experiment.threads = 0;
  copy.base.experiment.output.clear();
  const std::string text = copy.effective_toml();
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return experiment_detail::hex_text(h);
}

namespace experiment_detail {

Json meta_record(const ExperimentPlan& plan, const RunOptions& options, const SessionFacts& facts) {
  const ExperimentSettings& settings = plan.base.experiment;
  Json j;
  j["type"] = "meta";
  j["schema"] = 1;
  j["labecop"] = version_string();
  j["git"] = git_describe();
  j["build_type"] = build_type();
  j["compiler"] = compiler();
  j["host"] = host_name();
  j["cpus"] = facts.cpus;
  j["threads"] = facts.threads;
  j["seed"] = settings.seed;
  j["runs"] = settings.runs;
  j["model"] = plan.base.model_name;
  j["command_line"] = options.command_line;
  j["start_time"] = utc_now();
  j["resumed"] = facts.resumed;
  j["fingerprint"] = facts.fingerprint;
  j["effective_config"] = plan.effective_toml();
  // The effective configuration spells out every parameter; the summary's
  // "params" are those the file set, which merge_result_files reads here.
  Json given = Json::object();
  for (const ExperimentConfig& point : plan.points)
    for (const SolverEntry& s : point.solvers)
      given[point.point_label()][s.label] = Json::parse(params_json(s.given));
  j["params_given"] = std::move(given);
  // Only a share says which: files of whole experiments stay as they were.
  if (facts.partial) {
    Json share;
    share["shard"] =
        std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count);
    share["run_from"] = options.run_from;
    share["run_to"] = options.run_to < 0 ? Json(nullptr) : Json(options.run_to);
    share["points"] = options.points;
    j["share"] = std::move(share);
  }
  return j;
}

}  // namespace experiment_detail

}  // namespace labecop
