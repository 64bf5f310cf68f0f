#include "labecop/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "labecop/error.hpp"
#include "labecop/json.hpp"
#include "labecop/rng.hpp"
#include "labecop/version.hpp"

namespace labecop {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median_of(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t mid = v.size() / 2;
  return v.size() % 2 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
}

double mean_of(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double total = 0.0;
  for (double x : v) total += x;
  return total / static_cast<double>(v.size());
}

std::string hex64(std::uint64_t x) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
  return buf;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool is_jsonl(const std::string& path) { return ends_with(path, ".jsonl"); }

std::string params_json(const Params& p) {
  JsonWriter w;
  w.begin_object();
  for (const auto& [k, v] : p.values()) {
    w.key(k);
    std::visit(
        [&w](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, std::vector<double>>) {
            w.begin_array();
            for (double d : x) w.value(d);
            w.end_array();
          } else {
            w.value(x);
          }
        },
        v);
  }
  w.end_object();
  return w.take();
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// ---- CSV --------------------------------------------------------------------

const std::vector<std::string> kCsvColumns = {"point",
                                              "solver",
                                              "solver_name",
                                              "run",
                                              "seed",
                                              "discounted_return",
                                              "undiscounted_return",
                                              "steps",
                                              "mean_plan_time_s",
                                              "mean_episodes_per_step",
                                              "median_episodes_per_step",
                                              "first_episodes",
                                              "terminal_reason",
                                              "depletions",
                                              "ignored_observations",
                                              "fallback_actions",
                                              "error",
                                              "final_reward",
                                              "action_counts"};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"')
      out += "\"\"";
    else if (c == '\n' || c == '\r')
      out += ' ';  // keep one record per line
    else
      out += c;
  }
  return out + "\"";
}

std::string csv_number(double x) { return std::isfinite(x) ? json_number(x) : std::string(); }

std::vector<std::string> csv_split(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

// Action counts in a CSV field: "3;0;1;2", in the model's action order.
std::string join_counts(const std::vector<int>& counts) {
  std::string out;
  for (std::size_t i = 0; i < counts.size(); ++i) out += (i ? ";" : "") + std::to_string(counts[i]);
  return out;
}

std::vector<int> split_counts(const std::string& s) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t end = std::min(s.find(';', start), s.size());
    try {
      out.push_back(std::stoi(s.substr(start, end - start)));
    } catch (const std::exception&) {
      return {};
    }
    start = end + 1;
  }
  return out;
}

std::string run_record_csv(const RunRecord& r) {
  const RunResult& x = r.result;
  const std::vector<std::string> fields = {r.point_label,
                                           r.solver_label,
                                           r.solver_name,
                                           std::to_string(r.run),
                                           hex64(r.seed),
                                           csv_number(x.discounted_return),
                                           csv_number(x.undiscounted_return),
                                           std::to_string(x.steps),
                                           csv_number(x.mean_plan_time_s),
                                           csv_number(x.mean_episodes),
                                           csv_number(x.median_episodes),
                                           csv_number(x.first_episodes),
                                           x.terminal_reason,
                                           std::to_string(x.depletions),
                                           std::to_string(x.ignored_observations),
                                           std::to_string(x.fallback_actions),
                                           x.error,
                                           csv_number(x.final_reward),
                                           join_counts(x.action_counts)};
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + csv_field(fields[i]);
  return line;
}

double to_double(const std::string& s) {
  if (s.empty()) return kNaN;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return kNaN;
  }
}

std::uint64_t parse_hex(const std::string& s) {
  try {
    return std::stoull(s, nullptr, 16);
  } catch (const std::exception&) {
    throw Error(ErrorCode::io, "bad seed '" + s + "' in the result file");
  }
}

// ---- the result file --------------------------------------------------------------

class ResultWriter {
 public:
  ResultWriter(const std::string& path, bool append) : path_(path), csv_(!is_jsonl(path)) {
    const fs::path p(path);
    std::error_code ec;
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
    const bool had_content = append && fs::exists(p, ec) && fs::file_size(p, ec) > 0;
    out_.open(path, append ? std::ios::app : std::ios::trunc);
    if (!out_)
      throw Error(ErrorCode::io, "cannot open the result file '" + path + "' for writing", path);
    need_header_ = csv_ && !had_content;
  }

  void meta(const std::string& json) {
    write_line(csv_ ? "# meta " + json : json);
    if (need_header_) {
      std::string header;
      for (std::size_t i = 0; i < kCsvColumns.size(); ++i)
        header += (i ? "," : "") + kCsvColumns[i];
      write_line(header);
      need_header_ = false;
    }
  }
  void run(const RunRecord& r) { write_line(csv_ ? run_record_csv(r) : run_record_json(r)); }
  void summary(const std::string& json) { write_line(csv_ ? "# summary " + json : json); }

 private:
  void write_line(const std::string& line) {
    out_ << line << '\n';
    out_.flush();
    if (!out_) throw Error(ErrorCode::io, "writing the result file '" + path_ + "' failed", path_);
  }

  std::string path_;
  bool csv_;
  bool need_header_ = false;
  std::ofstream out_;
};

RunRecord record_from_json(const JsonValue& v) {
  auto num = [&v](const char* k) {
    const JsonValue* x = v.find(k);
    return x && x->is_number() ? x->number : kNaN;
  };
  auto str = [&v](const char* k) {
    const JsonValue* x = v.find(k);
    return x && x->is_string() ? x->string : std::string();
  };
  RunRecord r;
  r.point_label = str("point");
  r.solver_label = str("solver");
  r.solver_name = str("solver_name");
  r.run = static_cast<std::int64_t>(num("run"));
  r.seed = parse_hex(str("seed"));
  RunResult& x = r.result;
  x.discounted_return = num("discounted_return");
  x.undiscounted_return = num("undiscounted_return");
  x.steps = static_cast<int>(num("steps"));
  x.mean_plan_time_s = num("mean_plan_time_s");
  x.mean_episodes = num("mean_episodes_per_step");
  x.median_episodes = num("median_episodes_per_step");
  x.first_episodes = num("first_episodes");
  x.terminal_reason = str("terminal_reason");
  x.depletions = static_cast<int>(num("depletions"));
  x.ignored_observations = static_cast<int>(num("ignored_observations"));
  x.fallback_actions = static_cast<int>(num("fallback_actions"));
  x.error = str("error");
  x.final_reward = num("final_reward");
  if (const JsonValue* counts = v.find("action_counts"); counts && counts->is_array())
    for (const JsonValue& c : counts->items)
      x.action_counts.push_back(c.is_number() ? static_cast<int>(c.number) : 0);
  r.resumed = true;
  return r;
}

}  // namespace

// ---- statistics and records --------------------------------------------------------

SampleStats sample_stats(std::span<const double> values) {
  SampleStats s;
  s.n = values.size();
  if (s.n == 0) {
    s.mean = s.std = s.ci95 = kNaN;
    return s;
  }
  double total = 0.0;
  for (double x : values) total += x;
  s.mean = total / static_cast<double>(s.n);
  if (s.n < 2) {
    s.std = s.ci95 = kNaN;
    return s;
  }
  double sq = 0.0;
  for (double x : values) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / static_cast<double>(s.n - 1));
  s.ci95 = 1.96 * s.std / std::sqrt(static_cast<double>(s.n));
  return s;
}

std::string run_record_json(const RunRecord& r) {
  const RunResult& x = r.result;
  JsonWriter w;
  w.begin_object()
      .key("type")
      .value("run")
      .key("point")
      .value(r.point_label)
      .key("sweep")
      .raw(r.sweep_json)
      .key("solver")
      .value(r.solver_label)
      .key("solver_name")
      .value(r.solver_name)
      .key("run")
      .value(r.run)
      .key("seed")
      .value(hex64(r.seed))
      .key("discounted_return")
      .value(x.discounted_return)
      .key("undiscounted_return")
      .value(x.undiscounted_return)
      .key("steps")
      .value(x.steps)
      .key("mean_plan_time_s")
      .value(x.mean_plan_time_s)
      .key("mean_episodes_per_step")
      .value(x.mean_episodes)
      .key("median_episodes_per_step")
      .value(x.median_episodes)
      .key("first_episodes")
      .value(x.first_episodes)
      .key("terminal_reason")
      .value(x.terminal_reason)
      .key("depletions")
      .value(x.depletions)
      .key("ignored_observations")
      .value(x.ignored_observations)
      .key("fallback_actions")
      .value(x.fallback_actions);
  w.key("error");
  if (x.error.empty())
    w.null();
  else
    w.value(x.error);
  w.key("final_reward");
  if (std::isfinite(x.final_reward))
    w.value(x.final_reward);
  else
    w.null();
  w.key("action_counts").begin_array();
  for (int c : x.action_counts) w.value(c);
  w.end_array();
  w.end_object();
  return w.take();
}

ResultFileContents read_result_file(const std::string& path) {
  ResultFileContents out;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::io, "cannot read the result file '" + path + "'", path);
  const bool jsonl = is_jsonl(path);
  std::vector<std::string> header;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!in.good() && !in.eof()) break;
    std::string meta_json;
    if (jsonl) {
      JsonValue v;
      try {
        v = parse_json(line);
      } catch (const Error&) {
        if (in.peek() == EOF) break;  // a last line cut short by a kill
        throw Error(ErrorCode::io, "the result file '" + path + "' has a malformed record", path,
                    line_no, 1);
      }
      const JsonValue* type = v.find("type");
      const std::string t = type && type->is_string() ? type->string : "";
      if (t == "run")
        out.runs.push_back(record_from_json(v));
      else if (t == "meta" && out.fingerprint.empty())
        if (const JsonValue* f = v.find("fingerprint"); f && f->is_string())
          out.fingerprint = f->string;
      continue;
    }
    if (line.rfind("# meta ", 0) == 0) {
      if (out.fingerprint.empty()) {
        try {
          const JsonValue v = parse_json(line.substr(7));
          if (const JsonValue* f = v.find("fingerprint"); f && f->is_string())
            out.fingerprint = f->string;
        } catch (const Error&) {
        }
      }
      continue;
    }
    if (line[0] == '#') continue;
    const auto fields = csv_split(line);
    if (header.empty()) {
      header = fields;
      continue;
    }
    if (fields.size() != header.size()) {
      if (in.peek() == EOF) break;
      throw Error(ErrorCode::io, "the result file '" + path + "' has a malformed row", path,
                  line_no, 1);
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = fields[i];
    RunRecord r;
    r.point_label = row["point"];
    r.solver_label = row["solver"];
    r.solver_name = row["solver_name"];
    r.run = static_cast<std::int64_t>(to_double(row["run"]));
    r.seed = parse_hex(row["seed"]);
    RunResult& x = r.result;
    x.discounted_return = to_double(row["discounted_return"]);
    x.undiscounted_return = to_double(row["undiscounted_return"]);
    x.steps = static_cast<int>(to_double(row["steps"]));
    x.mean_plan_time_s = to_double(row["mean_plan_time_s"]);
    x.mean_episodes = to_double(row["mean_episodes_per_step"]);
    x.median_episodes = to_double(row["median_episodes_per_step"]);
    x.first_episodes = to_double(row["first_episodes"]);
    x.terminal_reason = row["terminal_reason"];
    x.depletions = static_cast<int>(to_double(row["depletions"]));
    x.ignored_observations = static_cast<int>(to_double(row["ignored_observations"]));
    x.fallback_actions = static_cast<int>(to_double(row["fallback_actions"]));
    x.error = row["error"];
    x.final_reward = to_double(row["final_reward"]);
    x.action_counts = split_counts(row["action_counts"]);
    r.resumed = true;
    out.runs.push_back(std::move(r));
  }
  return out;
}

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
  return hex64(h);
}

namespace {

bool selected(const SolverEntry& s, const std::vector<std::string>& selection) {
  if (selection.empty()) return true;
  return std::find(selection.begin(), selection.end(), s.label) != selection.end() ||
         std::find(selection.begin(), selection.end(), s.name) != selection.end();
}

std::string sweep_json_of(const ExperimentConfig& c) {
  std::string out = "{";
  for (std::size_t i = 0; i < c.point.size(); ++i)
    out += (i ? "," : "") + json_quote(c.point[i].key) + ":" + c.point[i].json;
  return out + "}";
}

}  // namespace

std::vector<SolverSummary> summarise(const ExperimentPlan& plan, std::span<const RunRecord> runs,
                                     const std::vector<std::string>& solvers) {
  std::vector<SolverSummary> rows;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const ExperimentConfig& c = plan.points[p];
    for (std::size_t j = 0; j < c.solvers.size(); ++j) {
      const SolverEntry& s = c.solvers[j];
      if (!selected(s, solvers)) continue;
      SolverSummary row;
      row.point = p;
      row.point_label = c.point_label();
      row.sweep_json = sweep_json_of(c);
      row.solver_label = s.label;
      row.solver_name = s.name;
      row.params_json = params_json(s.given);
      std::vector<double> returns, undiscounted, steps, episodes, medians, plan_times;
      for (const RunRecord& r : runs) {
        if (r.point_label != row.point_label || r.solver_label != s.label) continue;
        if (r.run >= c.experiment.runs) continue;  // beyond this session's run count
        if (r.failed()) {
          ++row.failed;
          continue;
        }
        returns.push_back(r.result.discounted_return);
        undiscounted.push_back(r.result.undiscounted_return);
        steps.push_back(r.result.steps);
        episodes.push_back(r.result.mean_episodes);
        medians.push_back(r.result.median_episodes);
        plan_times.push_back(r.result.mean_plan_time_s);
        const auto& counts = r.result.action_counts;
        if (row.actions_per_run.size() < counts.size()) row.actions_per_run.resize(counts.size());
        for (std::size_t a = 0; a < counts.size(); ++a) row.actions_per_run[a] += counts[a];
      }
      for (double& a : row.actions_per_run)
        a /= static_cast<double>(std::max<std::size_t>(returns.size(), 1));
      const SampleStats st = sample_stats(returns);
      row.runs = static_cast<std::int64_t>(st.n);
      row.mean = st.mean;
      row.std = st.std;
      row.ci95 = st.ci95;
      row.mean_undiscounted = mean_of(undiscounted);
      row.mean_steps = mean_of(steps);
      row.mean_episodes_per_step = mean_of(episodes);
      row.median_episodes_per_step = median_of(medians);
      row.mean_plan_time_s = mean_of(plan_times);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

std::string summary_json(const ExperimentPlan& plan, std::span<const SolverSummary> rows) {
  JsonWriter w;
  w.begin_object()
      .key("model")
      .value(plan.base.model_name)
      .key("runs")
      .value(plan.base.experiment.runs)
      .key("seed")
      .value(plan.base.experiment.seed);
  w.key("results").begin_array();
  for (const auto& r : rows) {
    w.begin_object().key("solver").value(r.solver_label).key("solver_name").value(r.solver_name);
    if (!plan.sweep.empty()) w.key("point").value(r.point_label).key("sweep").raw(r.sweep_json);
    w.key("runs")
        .value(r.runs)
        .key("failed")
        .value(r.failed)
        .key("mean")
        .value(r.mean)
        .key("ci95")
        .value(r.ci95)
        .key("std")
        .value(r.std)
        .key("mean_undiscounted")
        .value(r.mean_undiscounted)
        .key("mean_steps")
        .value(r.mean_steps)
        .key("mean_episodes_per_step")
        .value(r.mean_episodes_per_step)
        .key("median_episodes_per_step")
        .value(r.median_episodes_per_step)
        .key("mean_plan_time_s")
        .value(r.mean_plan_time_s);
    w.key("actions_per_run").begin_array();
    for (double a : r.actions_per_run) w.value(a);
    w.end_array().key("params").raw(r.params_json).end_object();
  }
  w.end_array().end_object();
  return w.take();
}

// ---- the runner -----------------------------------------------------------------------

namespace {

struct Task {
  std::size_t point;
  std::size_t solver;
  std::int64_t run;
};

using RunKey = std::tuple<std::string, std::string, std::int64_t>;  // point, solver label, run

struct Accumulator {
  double total = 0.0;
  std::int64_t n = 0;
};

}  // namespace

namespace {

void write_array(JsonWriter& w, std::span<const double> values) {
  w.begin_array();
  for (double v : values) w.value(v);
  w.end_array();
}

}  // namespace

std::string trace_records_json(const Model& model, const RunRecord& record) {
  std::string out;
  const auto dim = static_cast<std::size_t>(model.state_dim());
  for (std::size_t t = 0; t < record.result.trace.size(); ++t) {
    const StepRecord& st = record.result.trace[t];
    JsonWriter w;
    w.begin_object()
        .key("type")
        .value("step")
        .key("point")
        .value(record.point_label)
        .key("solver")
        .value(record.solver_label)
        .key("run")
        .value(record.run)
        .key("t")
        .value(static_cast<std::int64_t>(t))
        .key("state");
    write_array(w, st.state);
    w.key("action").value(st.action).key("action_name").value(model.action_name(st.action));
    w.key("observation");
    write_array(w, st.observation);
    w.key("reward").value(st.reward).key("terminal").value(st.terminal).key("next_state");
    write_array(w, st.next_state);
    w.key("episodes")
        .value(st.plan.episodes)
        .key("plan_time_s")
        .value(st.plan.plan_time_s)
        .key("depth")
        .value(st.plan.max_depth_reached)
        .key("root_q");
    write_array(w, st.plan.root_q);
    w.key("root_weight");
    write_array(w, st.plan.root_weight);
    w.key("belief").begin_array();
    for (std::size_t i = 0; i + dim <= st.belief_sample.size(); i += dim)
      write_array(w, std::span<const double>(st.belief_sample).subspan(i, dim));
    w.end_array();
    w.key("filter")
        .begin_object()
        .key("depleted")
        .value(st.filter.depleted)
        .key("observation_ignored")
        .value(st.filter.observation_ignored)
        .key("ess")
        .value(st.filter.ess)
        .end_object();
    w.end_object();
    out += w.str();
    out += '\n';
  }
  return out;
}

ExperimentResult run_experiment(const Registry& registry, const ExperimentPlan& plan,
                                const RunOptions& options) {
  ExperimentResult result;
  result.model_name = plan.base.model_name;
  const ExperimentSettings& settings = plan.base.experiment;

  // Which solvers run: check the selection names something.
  if (!options.solvers.empty()) {
    for (const auto& want : options.solvers) {
      bool found = false;
      std::vector<std::string> labels;
      for (const auto& s : plan.base.solvers) {
        labels.push_back(s.label);
        found = found || s.label == want || s.name == want;
      }
      if (!found)
        throw Error(ErrorCode::not_found, "--solver " + want +
                                              ": the experiment has no such solver (" +
                                              join_names(labels) + ")");
    }
  }

  // Build every model and planner once up front, so configuration problems
  // fail the experiment before any run instead of failing every run.
  std::vector<std::shared_ptr<const ModelFactory>> factories;
  for (const auto& c : plan.points) {
    factories.push_back(registry.make_model(c.model));
    const std::unique_ptr<Model> model = factories.back()->create();
    for (const auto& s : c.solvers)
      if (selected(s, options.solvers)) registry.make_planner(s.name, *model, s.params, 0);
  }

  // Runs already in the output file.
  std::set<RunKey> done;
  const std::string& output = settings.output;
  const std::string fingerprint = config_fingerprint(plan);
  std::error_code ec;
  if (options.resume && !output.empty() && fs::exists(output, ec)) {
    ResultFileContents previous = read_result_file(output);
    if (!previous.fingerprint.empty() && previous.fingerprint != fingerprint)
      throw Error(ErrorCode::config,
                  "--resume: '" + output +
                      "' was written by a different configuration "
                      "(only runs, threads and output may change); choose another --out",
                  output);
    for (auto& r : previous.runs) {
      if (r.failed()) continue;  // failed runs are run again
      done.insert({r.point_label, r.solver_label, r.run});
    }
    // Keep the records of this plan's points and solvers for the summary.
    for (auto& r : previous.runs) {
      for (std::size_t p = 0; p < plan.points.size(); ++p) {
        if (plan.points[p].point_label() != r.point_label) continue;
        for (std::size_t j = 0; j < plan.points[p].solvers.size(); ++j) {
          const SolverEntry& s = plan.points[p].solvers[j];
          if (s.label != r.solver_label || !selected(s, options.solvers) || r.failed()) continue;
          r.point = p;
          r.solver = j;
          r.sweep_json = sweep_json_of(plan.points[p]);
          result.runs.push_back(r);
        }
      }
    }
    // A record may appear twice when an earlier session was resumed after a
    // kill between writing it and recording it; keep one.
    std::sort(result.runs.begin(), result.runs.end(), [](const RunRecord& a, const RunRecord& b) {
      return std::tie(a.point, a.solver, a.run) < std::tie(b.point, b.solver, b.run);
    });
    result.runs.erase(std::unique(result.runs.begin(), result.runs.end(),
                                  [](const RunRecord& a, const RunRecord& b) {
                                    return a.point == b.point && a.solver == b.solver &&
                                           a.run == b.run;
                                  }),
                      result.runs.end());
    result.resumed_runs = static_cast<std::int64_t>(result.runs.size());
  }

  // The work: runs outermost within a point so that an interrupted experiment
  // has every solver on the same first runs (common random numbers).
  std::vector<Task> tasks;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    const ExperimentConfig& c = plan.points[p];
    const std::string label = c.point_label();
    for (std::int64_t i = 0; i < c.experiment.runs; ++i)
      for (std::size_t j = 0; j < c.solvers.size(); ++j) {
        if (!selected(c.solvers[j], options.solvers)) continue;
        if (done.count({label, c.solvers[j].label, i})) continue;
        tasks.push_back({p, j, i});
      }
  }

  unsigned hw = std::thread::hardware_concurrency();
  if (hw == 0) hw = 1;
  std::int64_t threads = settings.threads > 0 ? settings.threads : static_cast<std::int64_t>(hw);
  threads = std::max<std::int64_t>(
      1, std::min<std::int64_t>(threads, static_cast<std::int64_t>(tasks.size())));
  result.threads = static_cast<int>(threads);

  std::unique_ptr<ResultWriter> writer;
  if (!output.empty()) {
    // A last line cut short by a kill would corrupt the next record: drop it.
    if (options.resume && fs::exists(output, ec)) {
      std::ifstream in(output, std::ios::binary);
      const std::string content((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
      in.close();
      if (!content.empty() && content.back() != '\n') {
        const auto last = content.find_last_of('\n');
        fs::resize_file(output, last == std::string::npos ? 0 : last + 1, ec);
      }
    }
    writer = std::make_unique<ResultWriter>(output, options.resume);
    JsonWriter meta;
    meta.begin_object()
        .key("type")
        .value("meta")
        .key("schema")
        .value(1)
        .key("labecop")
        .value(version_string())
        .key("git")
        .value(git_describe())
        .key("build_type")
        .value(build_type())
        .key("compiler")
        .value(compiler())
        .key("host")
        .value(host_name())
        .key("cpus")
        .value(static_cast<std::int64_t>(hw))
        .key("threads")
        .value(threads)
        .key("seed")
        .value(settings.seed)
        .key("runs")
        .value(settings.runs)
        .key("model")
        .value(plan.base.model_name)
        .key("command_line")
        .value(options.command_line)
        .key("start_time")
        .value(utc_now())
        .key("resumed")
        .value(options.resume && result.resumed_runs > 0)
        .key("fingerprint")
        .value(fingerprint)
        .key("effective_config")
        .value(plan.effective_toml())
        .end_object();
    writer->meta(meta.str());
  }

  std::ofstream trace;
  if (!options.trace_path.empty()) {
    trace.open(options.trace_path, options.resume ? std::ios::app : std::ios::trunc);
    if (!trace)
      throw Error(ErrorCode::io, "cannot write the trace file '" + options.trace_path + "'");
    const std::unique_ptr<Model> model = factories.front()->create();
    JsonWriter head;
    head.begin_object()
        .key("type")
        .value("trace_meta")
        .key("schema")
        .value(1)
        .key("model")
        .value(plan.base.model_name)
        .key("state_dim")
        .value(model->state_dim())
        .key("obs_dim")
        .value(model->obs_dim())
        .key("discount")
        .value(model->discount())
        .key("actions")
        .begin_array();
    for (int a = 0; a < model->num_actions(); ++a) head.value(model->action_name(a));
    head.end_array()
        .key("belief_rows")
        .value(static_cast<std::int64_t>(options.trace_particles))
        .end_object();
    trace << head.str() << '\n' << std::flush;
  }

  std::map<std::pair<std::size_t, std::size_t>, Accumulator> means;
  for (const auto& r : result.runs) {
    auto& a = means[{r.point, r.solver}];
    a.total += r.result.discounted_return;
    ++a.n;
  }

  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr fatal;
  const auto start = std::chrono::steady_clock::now();
  std::int64_t finished = 0;
  const auto total = static_cast<std::int64_t>(tasks.size());

  auto cancelled = [&] {
    return stop.load(std::memory_order_relaxed) ||
           (options.cancel && options.cancel->load(std::memory_order_relaxed));
  };

  auto worker = [&] {
    std::vector<std::unique_ptr<Model>> models(plan.points.size());
    for (;;) {
      if (cancelled()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= tasks.size()) return;
      const Task& task = tasks[k];
      const ExperimentConfig& c = plan.points[task.point];
      const SolverEntry& s = c.solvers[task.solver];

      RunRecord rec;
      rec.point = task.point;
      rec.point_label = c.point_label();
      rec.sweep_json = sweep_json_of(c);
      rec.solver = task.solver;
      rec.solver_label = s.label;
      rec.solver_name = s.name;
      rec.run = task.run;
      rec.seed = derive_seed(c.experiment.seed, static_cast<std::uint64_t>(task.run));
      try {
        if (!models[task.point]) models[task.point] = factories[task.point]->create();
        const Model& model = *models[task.point];
        // A fresh planner per run: its seed is part of the run's seed, so the
        // result does not depend on which worker ran it or what it ran before.
        const std::unique_ptr<Planner> planner =
            registry.make_planner(s.name, model, s.params, RunSeeds::of(rec.seed).planner);
        SimOptions sim;
        sim.budget = Budget{c.planning.time_s, c.planning.episodes};
        sim.particles = static_cast<std::size_t>(c.planning.particles);
        sim.max_steps = static_cast<int>(c.experiment.max_steps);
        sim.record_trace = trace.is_open();
        sim.trace_particles = options.trace_particles;
        rec.result = simulate_run(model, *planner, sim, rec.seed);
      } catch (const std::exception& e) {
        rec.result.terminal_reason = "error";
        rec.result.error = e.what();
      }

      std::string trace_text;
      if (trace.is_open() && models[task.point])
        trace_text = trace_records_json(*models[task.point], rec);
      rec.result.trace.clear();
      rec.result.trace.shrink_to_fit();

      std::lock_guard<std::mutex> lock(mutex);
      try {
        if (writer) writer->run(rec);
        if (trace.is_open()) {
          trace << trace_text << std::flush;
          if (!trace) throw Error(ErrorCode::io, "writing the trace file failed");
        }
      } catch (...) {
        if (!fatal) fatal = std::current_exception();
        stop = true;
        return;
      }
      ++finished;
      ++result.new_runs;
      Progress progress;
      if (rec.failed()) {
        ++result.failed_runs;
        if (result.first_error.empty())
          result.first_error = s.label + " run " + std::to_string(rec.run) +
                               (rec.point_label.empty() ? "" : " (" + rec.point_label + ")") +
                               ": " + rec.result.error;
      } else {
        auto& a = means[{rec.point, rec.solver}];
        a.total += rec.result.discounted_return;
        ++a.n;
      }
      const auto& acc = means[{rec.point, rec.solver}];
      progress.done = finished;
      progress.total = total;
      progress.failed = result.failed_runs;
      progress.elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress.eta_s = progress.elapsed_s / static_cast<double>(finished) *
                       static_cast<double>(total - finished);
      progress.point_label = rec.point_label;
      progress.solver_label = rec.solver_label;
      progress.solver_runs = acc.n;
      progress.running_mean = acc.n > 0 ? acc.total / static_cast<double>(acc.n) : kNaN;
      result.runs.push_back(std::move(rec));
      if (options.progress) {
        bool keep_going = true;
        try {
          keep_going = options.progress(progress);
        } catch (...) {
          keep_going = false;  // a throwing callback must not take the run down with it
        }
        if (!keep_going) stop = true;
      }
    }
  };

  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (std::int64_t t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (fatal) std::rethrow_exception(fatal);
  result.cancelled = finished < total;

  std::sort(result.runs.begin(), result.runs.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::tie(a.point, a.solver, a.run) < std::tie(b.point, b.solver, b.run);
  });
  result.summaries = summarise(plan, result.runs, options.solvers);
  // Failed runs of this session are counted in the summary's "failed" column.
  result.summary_json = summary_json(plan, result.summaries);
  if (writer) {
    // The summary object itself, tagged, so a reader finds the same fields.
    std::string record = "{\"type\":\"summary\",\"cancelled\":";
    record += result.cancelled ? "true" : "false";
    record += ",\"failed_runs\":" + std::to_string(result.failed_runs) + ",";
    record += result.summary_json.substr(1);
    writer->summary(record);
  }
  return result;
}

}  // namespace labecop
