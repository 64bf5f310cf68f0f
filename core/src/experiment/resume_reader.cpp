// Reading a result file back for --resume: the runs it holds and the
// fingerprint of the configuration that wrote it. A last line cut short by a
// kill is skipped; a malformed line anywhere else is an error.
#include <exception>
#include <fstream>
#include <limits>
#include <map>

#include "labecop/csv.hpp"
#include "labecop/error.hpp"
#include "labecop/experiment.hpp"
#include "labecop/json_number.hpp"
#include "records.hpp"

namespace labecop {

namespace {

using experiment_detail::seed_from_text;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RunRecord record_from_json(const nlohmann::json& v) {
  auto num = [&v](const char* k) {
    const auto it = v.find(k);
    return it != v.end() && it->is_number() ? it->get<double>() : kNaN;
  };
  auto str = [&v](const char* k) {
    const auto it = v.find(k);
    return it != v.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  RunRecord r;
  r.point_label = str("point");
  r.solver_label = str("solver");
  r.solver_name = str("solver_name");
  r.run = static_cast<std::int64_t>(num("run"));
  r.seed = seed_from_text(str("seed"));
  RunResult& x = r.result;
  auto real = [&v](const char* k) {
    const auto it = v.find(k);
    return it != v.end() ? number_from_json(*it) : kNaN;
  };
  x.discounted_return = real("discounted_return");
  x.undiscounted_return = real("undiscounted_return");
  x.steps = static_cast<int>(num("steps"));
  x.mean_plan_time_s = real("mean_plan_time_s");
  x.mean_episodes = real("mean_episodes_per_step");
  x.median_episodes = real("median_episodes_per_step");
  x.first_episodes = real("first_episodes");
  x.terminal_reason = str("terminal_reason");
  x.depletions = static_cast<int>(num("depletions"));
  x.ignored_observations = static_cast<int>(num("ignored_observations"));
  x.fallback_actions = static_cast<int>(num("fallback_actions"));
  x.error = str("error");
  x.final_reward = real("final_reward");
  if (const auto counts = v.find("action_counts"); counts != v.end() && counts->is_array())
    for (const auto& c : *counts)
      x.action_counts.push_back(c.is_number() ? static_cast<int>(c.get<double>()) : 0);
  r.resumed = true;
  return r;
}

// The "fingerprint" member of a meta record, or "".
std::string fingerprint_of(const nlohmann::json& meta) {
  const auto f = meta.find("fingerprint");
  return f != meta.end() && f->is_string() ? f->get<std::string>() : std::string();
}

double to_double(const std::string& s) {
  if (s.empty()) return kNaN;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return kNaN;
  }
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

RunRecord record_from_csv(std::map<std::string, std::string>& row) {
  RunRecord r;
  r.point_label = row["point"];
  r.solver_label = row["solver"];
  r.solver_name = row["solver_name"];
  r.run = static_cast<std::int64_t>(to_double(row["run"]));
  r.seed = seed_from_text(row["seed"]);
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
  return r;
}

// Reads the file line by line; `on_line(line, last)` handles one non-empty
// line, `last` telling whether nothing follows it (so it may be torn).
template <class OnLine>
void for_each_line(const std::string& path, OnLine&& on_line) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::io, "cannot read the result file '" + path + "'", path);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!in.good() && !in.eof()) break;
    if (!on_line(line, line_no, in.peek() == EOF)) break;
  }
}

void read_jsonl(const std::string& path, ResultFileContents& out) {
  for_each_line(path, [&](const std::string& line, int line_no, bool last) {
    const nlohmann::json v = nlohmann::json::parse(line, nullptr, false);
    if (v.is_discarded()) {
      if (last) return false;  // a last line cut short by a kill
      throw Error(ErrorCode::io, "the result file '" + path + "' has a malformed record", path,
                  line_no, 1);
    }
    const auto type = v.is_object() ? v.find("type") : v.end();
    const std::string t = type != v.end() && type->is_string() ? type->get<std::string>() : "";
    if (t == "run")
      out.runs.push_back(record_from_json(v));
    else if (t == "meta" && out.fingerprint.empty())
      out.fingerprint = fingerprint_of(v);
    return true;
  });
}

void read_csv(const std::string& path, ResultFileContents& out) {
  std::vector<std::string> header;
  for_each_line(path, [&](const std::string& line, int line_no, bool last) {
    if (line.rfind("# meta ", 0) == 0) {
      if (out.fingerprint.empty()) {
        const nlohmann::json v = nlohmann::json::parse(line.substr(7), nullptr, false);
        if (v.is_object()) out.fingerprint = fingerprint_of(v);
      }
      return true;
    }
    if (line[0] == '#') return true;
    const auto fields = csv_split(line);
    if (header.empty()) {
      header = fields;
      return true;
    }
    if (fields.size() != header.size()) {
      if (last) return false;
      throw Error(ErrorCode::io, "the result file '" + path + "' has a malformed row", path,
                  line_no, 1);
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = fields[i];
    out.runs.push_back(record_from_csv(row));
    return true;
  });
}

}  // namespace

ResultFileContents read_result_file(const std::string& path) {
  ResultFileContents out;
  if (experiment_detail::is_jsonl_path(path))
    read_jsonl(path, out);
  else
    read_csv(path, out);
  return out;
}

}  // namespace labecop
