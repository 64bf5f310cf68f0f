// The effective configuration as TOML: every default filled in, with comments
// that say where it came from, so that loading it again gives the same
// configuration (and its text is what a result file's fingerprint hashes).
// No TOML library writes comments or keeps this key order, so it is written here.
#include "toml_writer.hpp"

#include <cctype>
#include <cstdio>
#include <limits>
#include <sstream>

#include "labecop/config.hpp"

namespace labecop {

namespace config_detail {

std::string toml_quote(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

namespace {
bool is_bare_key(const std::string& k) {
  if (k.empty()) return false;
  for (const char c : k)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') return false;
  return true;
}
}  // namespace

std::string toml_key(const std::string& dotted) {
  std::string out;
  std::size_t start = 0;
  for (;;) {
    const auto dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!out.empty()) out += '.';
    out += is_bare_key(part) ? part : toml_quote(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

std::string toml_value(const ParamValue& v) {
  if (const auto* s = std::get_if<std::string>(&v)) return toml_quote(*s);
  return format_param_value(v);  // numbers, booleans and lists are already TOML
}

std::string node_toml(const CNode& n) {
  switch (n.kind) {
    case CNode::Kind::string:
      return toml_quote(n.str);
    case CNode::Kind::integer:
      return std::to_string(n.integer);
    case CNode::Kind::real:
      return format_param_value(n.real);
    case CNode::Kind::boolean:
      return n.boolean ? "true" : "false";
    case CNode::Kind::array: {
      std::string out = "[";
      for (std::size_t i = 0; i < n.items.size(); ++i)
        out += (i ? ", " : "") + node_toml(n.items[i]);
      return out + "]";
    }
    case CNode::Kind::table: {
      std::string out = "{ ";
      for (std::size_t i = 0; i < n.entries.size(); ++i)
        out += (i ? ", " : "") + toml_key(n.entries[i].key) + " = " + node_toml(n.entries[i].value);
      return out + (n.entries.empty() ? "}" : " }");
    }
    case CNode::Kind::other:
      return toml_quote(n.str);
  }
  return "";
}

}  // namespace config_detail

using config_detail::toml_key;
using config_detail::toml_quote;
using config_detail::toml_value;

namespace {

void write_params(std::ostringstream& os, const Params& params) {
  for (const auto& [k, v] : params.values()) os << toml_key(k) << " = " << toml_value(v) << "\n";
}

// A seed above the largest TOML integer is written as its digits in a string,
// which the loader reads back as the same seed.
std::string seed_toml(std::uint64_t seed) {
  const std::string digits = std::to_string(seed);
  if (seed <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return digits;
  return '"' + digits + '"';
}

}  // namespace

std::string ExperimentConfig::point_label() const {
  std::string out;
  for (const auto& a : point) out += (out.empty() ? "" : ", ") + a.key + "=" + a.toml;
  return out;
}

std::string ExperimentConfig::effective_toml() const {
  std::ostringstream os;
  os << "# effective configuration: every default filled in\n";
  os << "schema = 1\n";
  if (!source.empty()) os << "# from " << source << "\n";
  os << "\n[model]\n";
  if (!model.host.empty()) {
    os << "host = " << toml_quote(model.host) << "\n";
  } else if (!model.scenario.empty()) {
    os << "scenario = " << toml_quote(model.scenario) << "\n";
  } else {
    os << "script = " << toml_quote(model.script_path) << "\n";
    write_params(os, model.script_options);
  }
  if (model.host.empty()) {
    os << "\n[model.params]\n";
    write_params(os, model.params);
  }
  for (const auto& s : solvers) {
    os << "\n[[solver]]\nname = " << toml_quote(s.name) << "\nlabel = " << toml_quote(s.label)
       << "\n";
    write_params(os, s.params);
  }
  os << "\n[planning]\n"
     << "time_s = " << format_param_value(planning.time_s) << "\n"
     << "episodes = " << planning.episodes << "\n"
     << "particles = " << planning.particles << "\n";
  // Written only when set, so files of plain-SIR experiments stay as they were.
  if (planning.rejuvenation_moves != 0)
    os << "rejuvenation_moves = " << planning.rejuvenation_moves << "\n";
  os << "\n[experiment]\n"
     << "runs = " << experiment.runs << "\n"
     << "seed = " << seed_toml(experiment.seed) << "\n"
     << "threads = " << experiment.threads << "\n"
     << "max_steps = " << experiment.max_steps << "\n";
  if (!experiment.output.empty()) os << "output = " << toml_quote(experiment.output) << "\n";
  if (!point.empty()) {
    os << "\n# sweep point: " << point_label() << "\n";
  }
  return os.str();
}

std::string ExperimentPlan::effective_toml() const {
  std::string out = base.effective_toml();
  for (const auto& axis : sweep) {
    out += "\n[[sweep]]\nkey = " + toml_quote(axis.key) + "\nvalues = [";
    for (std::size_t i = 0; i < axis.values_toml.size(); ++i)
      out += (i ? ", " : "") + axis.values_toml[i];
    out += "]\n";
  }
  return out;
}

}  // namespace labecop
