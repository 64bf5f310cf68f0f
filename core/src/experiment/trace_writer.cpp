#include "trace_writer.hpp"

#include "labecop/error.hpp"
#include "labecop/json_text.hpp"
#include "records.hpp"

namespace labecop {

namespace {

using experiment_detail::Json;

Json number_array(std::span<const double> values) {
  Json a = Json::array();
  for (double v : values) a.emplace_back(json_number(v));
  return a;
}

Json step_record(const Model& model, const RunRecord& record, std::size_t t) {
  const StepRecord& st = record.result.trace[t];
  const auto dim = static_cast<std::size_t>(model.state_dim());
  Json j;
  j["type"] = "step";
  j["point"] = record.point_label;
  j["solver"] = record.solver_label;
  j["run"] = record.run;
  j["t"] = static_cast<std::int64_t>(t);
  j["state"] = number_array(st.state);
  j["action"] = st.action;
  j["action_name"] = model.action_name(st.action);
  j["observation"] = number_array(st.observation);
  j["reward"] = json_number(st.reward);
  j["terminal"] = st.terminal;
  j["next_state"] = number_array(st.next_state);
  j["episodes"] = st.plan.episodes;
  j["reused_episodes"] = st.plan.reused_episodes;
  j["plan_time_s"] = json_number(st.plan.plan_time_s);
  j["depth"] = st.plan.max_depth_reached;
  j["root_q"] = number_array(st.plan.root_q);
  j["root_weight"] = number_array(st.plan.root_weight);
  Json belief = Json::array();
  for (std::size_t i = 0; i + dim <= st.belief_sample.size(); i += dim)
    belief.push_back(number_array(std::span<const double>(st.belief_sample).subspan(i, dim)));
  j["belief"] = std::move(belief);
  Json filter;
  filter["depleted"] = st.filter.depleted;
  filter["observation_ignored"] = st.filter.observation_ignored;
  filter["ess"] = json_number(st.filter.ess);
  j["filter"] = std::move(filter);
  return j;
}

}  // namespace

std::string trace_records_json(const Model& model, const RunRecord& record) {
  std::string out;
  for (std::size_t t = 0; t < record.result.trace.size(); ++t) {
    out += json_text(step_record(model, record, t));
    out += '\n';
  }
  return out;
}

namespace experiment_detail {

TraceWriter::TraceWriter(const std::string& path, bool append, const ExperimentPlan& plan,
                         const Model& model, std::size_t belief_rows) {
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw Error(ErrorCode::io, "cannot write the trace file '" + path + "'");
  Json head;
  head["type"] = "trace_meta";
  head["schema"] = 1;
  head["model"] = plan.base.model_name;
  head["state_dim"] = model.state_dim();
  head["obs_dim"] = model.obs_dim();
  head["discount"] = json_number(model.discount());
  Json actions = Json::array();
  for (int a = 0; a < model.num_actions(); ++a) actions.push_back(model.action_name(a));
  head["actions"] = std::move(actions);
  head["belief_rows"] = static_cast<std::int64_t>(belief_rows);
  out_ << json_text(head) << '\n' << std::flush;
}

void TraceWriter::write(const std::string& records) {
  out_ << records << std::flush;
  if (!out_) throw Error(ErrorCode::io, "writing the trace file failed");
}

}  // namespace experiment_detail

}  // namespace labecop
