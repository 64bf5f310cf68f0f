// Reading a result file back for --resume: the runs it holds and the
// fingerprints of the configurations that wrote them. A last line cut short by
// a kill is skipped; a malformed line anywhere else is an error.
#include <algorithm>
#include <cmath>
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

// A run record whose integer field is missing or is not an integer of its
// type's range: casting such a value would be undefined behaviour, so the
// record is malformed (found by the fuzz_result_file target).
struct BadIntegerField {
  const char* field;
};

template <class Int>
Int integer_field(double v, const char* field) {
  const double lowest = static_cast<double>(std::numeric_limits<Int>::min());
  if (!(v == std::floor(v)) || v < lowest || v >= -lowest) throw BadIntegerField{field};
  return static_cast<Int>(v);
}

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
  r.run = integer_field<std::int64_t>(num("run"), "run");
  r.seed = seed_from_text(str("seed"));
  RunResult& x = r.result;
  auto real = [&v](const char* k) {
    const auto it = v.find(k);
    return it != v.end() ? number_from_json(*it) : kNaN;
  };
  x.discounted_return = real("discounted_return");
  x.undiscounted_return = real("undiscounted_return");
  x.steps = integer_field<int>(num("steps"), "steps");
  x.mean_plan_time_s = real("mean_plan_time_s");
  x.mean_episodes = real("mean_episodes_per_step");
  x.median_episodes = real("median_episodes_per_step");
  x.first_episodes = real("first_episodes");
  x.terminal_reason = str("terminal_reason");
  x.depletions = integer_field<int>(num("depletions"), "depletions");
  x.ignored_observations = integer_field<int>(num("ignored_observations"), "ignored_observations");
  x.fallback_actions = integer_field<int>(num("fallback_actions"), "fallback_actions");
  x.error = str("error");
  x.final_reward = real("final_reward");
  if (const auto counts = v.find("action_counts"); counts != v.end() && counts->is_array())
    for (const auto& c : *counts)
      x.action_counts.push_back(c.is_number() ? integer_field<int>(c.get<double>(), "action_counts")
                                              : 0);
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
  r.run = integer_field<std::int64_t>(to_double(row["run"]), "run");
  r.seed = seed_from_text(row["seed"]);
  RunResult& x = r.result;
  x.discounted_return = to_double(row["discounted_return"]);
  x.undiscounted_return = to_double(row["undiscounted_return"]);
  x.steps = integer_field<int>(to_double(row["steps"]), "steps");
  x.mean_plan_time_s = to_double(row["mean_plan_time_s"]);
  x.mean_episodes = to_double(row["mean_episodes_per_step"]);
  x.median_episodes = to_double(row["median_episodes_per_step"]);
  x.first_episodes = to_double(row["first_episodes"]);
  x.terminal_reason = row["terminal_reason"];
  x.depletions = integer_field<int>(to_double(row["depletions"]), "depletions");
  x.ignored_observations =
      integer_field<int>(to_double(row["ignored_observations"]), "ignored_observations");
  x.fallback_actions = integer_field<int>(to_double(row["fallback_actions"]), "fallback_actions");
  x.error = row["error"];
  x.final_reward = to_double(row["final_reward"]);
  x.action_counts = split_counts(row["action_counts"]);
  r.resumed = true;
  return r;
}

SessionMeta session_of(const nlohmann::json& meta) {
  auto str = [&meta](const char* k) {
    const auto it = meta.find(k);
    return it != meta.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  auto whole = [&meta](const char* k) -> std::int64_t {
    const auto it = meta.find(k);
    return it != meta.end() && it->is_number_integer() ? it->get<std::int64_t>() : 0;
  };
  SessionMeta s;
  s.fingerprint = fingerprint_of(meta);
  s.host = str("host");
  s.cpus = whole("cpus");
  s.runs = whole("runs");
  s.model = str("model");
  s.effective_config = str("effective_config");
  if (const auto given = meta.find("params_given"); given != meta.end() && given->is_object())
    s.params_given = given->dump();
  return s;
}

// Which configuration wrote each run record: the one of the latest meta
// record before it.
class Attribution {
 public:
  explicit Attribution(ResultFileContents& out) : out_(out) {}

  void meta(const nlohmann::json& record) {
    current_ = fingerprint_of(record);
    out_.sessions.push_back(session_of(record));
    if (!seen_meta_) out_.fingerprint = current_;
    seen_meta_ = true;
    if (!current_.empty() && std::find(out_.fingerprints.begin(), out_.fingerprints.end(),
                                       current_) == out_.fingerprints.end())
      out_.fingerprints.push_back(current_);
  }

  void run(RunRecord record, int line_no) {
    if (current_.empty() && out_.first_unattributed_line == 0)
      out_.first_unattributed_line = line_no;
    out_.runs.push_back(std::move(record));
  }

 private:
  ResultFileContents& out_;
  std::string current_;  // "" before the first meta record, or when it has none
  bool seen_meta_ = false;
};

// Hands `on_line(line, line_no)` each non-empty finished line of the file. The
// writer flushes a record with its newline (result_writer.hpp), so a last
// line without one is torn and skipped, as drop_torn_last_line cuts it off.
template <class OnLine>
void for_each_line(const std::string& path, OnLine&& on_line) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::io, "cannot read the result file '" + path + "'", path);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (in.eof()) break;  // no newline after it
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) on_line(line, line_no);
  }
  if (in.bad()) throw Error(ErrorCode::io, "reading the result file '" + path + "' failed", path);
}

Error malformed(const std::string& path, const std::string& what, int line_no) {
  return Error(ErrorCode::io,
               "the result file '" + path + "' has a malformed " + what +
                   "; repair or delete that line, or use a new --out file",
               path, line_no, 1);
}

template <class Read>
RunRecord checked_record(const std::string& path, int line_no, Read&& read) {
  try {
    return read();
  } catch (const BadIntegerField& bad) {
    throw malformed(path, std::string("run record (its '") + bad.field + "' is not an integer)",
                    line_no);
  }
}

void read_jsonl(const std::string& path, ResultFileContents& out) {
  Attribution attribution(out);
  for_each_line(path, [&](const std::string& line, int line_no) {
    const nlohmann::json v = nlohmann::json::parse(line, nullptr, false);
    if (v.is_discarded() || !v.is_object()) throw malformed(path, "record", line_no);
    const auto type = v.find("type");
    const std::string t = type != v.end() && type->is_string() ? type->get<std::string>() : "";
    if (t == "run")
      attribution.run(checked_record(path, line_no, [&] { return record_from_json(v); }), line_no);
    else if (t == "meta")
      attribution.meta(v);
  });
}

void read_csv(const std::string& path, ResultFileContents& out) {
  Attribution attribution(out);
  std::vector<std::string> header;
  for_each_line(path, [&](const std::string& line, int line_no) {
    if (line.rfind("# meta ", 0) == 0) {
      const nlohmann::json v = nlohmann::json::parse(line.substr(7), nullptr, false);
      if (!v.is_object()) throw malformed(path, "meta record", line_no);
      attribution.meta(v);
      return;
    }
    if (line[0] == '#') return;
    const auto fields = csv_split(line);
    if (header.empty()) {
      header = fields;
      return;
    }
    if (fields.size() != header.size()) throw malformed(path, "row", line_no);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = fields[i];
    attribution.run(checked_record(path, line_no, [&] { return record_from_csv(row); }), line_no);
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
