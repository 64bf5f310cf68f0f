#include "jsonl_writer.hpp"

#include "labecop/json_text.hpp"

namespace labecop::experiment_detail {

Json run_record_object(const RunRecord& r) {
  const RunResult& x = r.result;
  Json j;
  j["type"] = "run";
  j["point"] = r.point_label;
  j["sweep"] = Json::parse(r.sweep_json);
  j["solver"] = r.solver_label;
  j["solver_name"] = r.solver_name;
  j["run"] = r.run;
  j["seed"] = hex_text(r.seed);
  j["discounted_return"] = json_number(x.discounted_return);
  j["undiscounted_return"] = json_number(x.undiscounted_return);
  j["steps"] = x.steps;
  j["mean_plan_time_s"] = json_number(x.mean_plan_time_s);
  j["mean_episodes_per_step"] = json_number(x.mean_episodes);
  j["median_episodes_per_step"] = json_number(x.median_episodes);
  j["first_episodes"] = json_number(x.first_episodes);
  j["terminal_reason"] = x.terminal_reason;
  j["depletions"] = x.depletions;
  j["ignored_observations"] = x.ignored_observations;
  j["fallback_actions"] = x.fallback_actions;
  j["error"] = x.error.empty() ? Json(nullptr) : Json(x.error);
  j["final_reward"] = json_number(x.final_reward);
  j["action_counts"] = x.action_counts;
  return j;
}

void JsonlWriter::meta(const Json& record) { write_line(json_text(record)); }

void JsonlWriter::run(const RunRecord& record) { write_line(json_text(run_record_object(record))); }

void JsonlWriter::summary(const Json& record) { write_line(json_text(record)); }

}  // namespace labecop::experiment_detail

namespace labecop {

std::string run_record_json(const RunRecord& record) {
  return json_text(experiment_detail::run_record_object(record));
}

}  // namespace labecop
