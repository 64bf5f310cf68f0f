// Sweeps: each [[sweep]] names a dotted key and its values; every combination
// is written into a copy of the tree and validated as its own configuration.
#include "sweeps.hpp"

#include <optional>

#include "json_writer.hpp"
#include "labecop/json_text.hpp"
#include "overrides.hpp"
#include "schema.hpp"
#include "toml_writer.hpp"

namespace labecop::config_detail {

namespace {

constexpr std::size_t kMaxSweepPoints = 100000;

// One [[sweep]] table; nullopt (with diagnostics) when it lacks key or values.
std::optional<SweepSpec> extract_axis(const CNode& t, Diags& diags) {
  const CEntry* key = nullptr;
  const CEntry* values = nullptr;
  for (const auto& e : t.entries) {
    if (e.key == "key")
      key = &e;
    else if (e.key == "values")
      values = &e;
    else
      diags.add(e.key_loc, unknown_key_message(e.key, "[[sweep]]", {"key", "values"}));
  }
  bool ok = true;
  if (!key) {
    diags.add(t.loc, "[[sweep]] needs key = \"...\" (a dotted path, e.g. solver.pomcp.c)");
    ok = false;
  } else if (key->value.kind != CNode::Kind::string) {
    diags.add(key->value.loc,
              "'key' in [[sweep]] must be a string, got " + type_phrase(key->value));
    ok = false;
  }
  if (!values) {
    diags.add(t.loc, "[[sweep]] needs values = [...]");
    ok = false;
  } else if (values->value.kind != CNode::Kind::array || values->value.items.empty()) {
    diags.add(values->value.loc,
              "'values' in [[sweep]] must be a non-empty array, got " +
                  (values->value.kind == CNode::Kind::array ? std::string("an empty array")
                                                            : type_phrase(values->value)));
    ok = false;
  }
  if (!ok) return std::nullopt;
  SweepSpec s;
  s.axis.key = key->value.str;
  s.key_loc = key->value.loc;
  for (const auto& v : values->value.items) {
    s.axis.values_toml.push_back(node_toml(v));
    s.values.push_back(v);
  }
  return s;
}

}  // namespace

std::vector<SweepSpec> extract_sweeps(const CNode& root, Diags& diags) {
  std::vector<SweepSpec> out;
  const CEntry* sweep = root.find("sweep");
  if (!sweep) return out;
  if (sweep->value.kind != CNode::Kind::array) {
    diags.add(sweep->value.loc,
              "'sweep' must be an array of tables: write each axis as a "
              "[[sweep]] section with key and values");
    return out;
  }
  for (const CNode& t : sweep->value.items) {
    if (t.kind != CNode::Kind::table) {
      diags.add(t.loc, "each [[sweep]] must be a table with key and values");
      continue;
    }
    std::optional<SweepSpec> s = extract_axis(t, diags);
    if (!s) continue;
    for (const auto& other : out)
      if (other.axis.key == s->axis.key)
        diags.add(s->key_loc, "the sweep key '" + s->axis.key + "' is listed twice");
    out.push_back(std::move(*s));
  }
  return out;
}

std::vector<ValidatedPoint> sweep_points(const CNode& root, const std::vector<SweepSpec>& sweeps,
                                         Validator& validator, Diags& diags) {
  std::vector<ValidatedPoint> points;
  std::size_t combinations = 1;
  for (const auto& s : sweeps) combinations *= s.values.size();
  if (combinations > kMaxSweepPoints) {
    diags.add(sweeps.front().key_loc, "the sweep has " + std::to_string(combinations) +
                                          " points; at most 100000 are allowed");
    return points;
  }
  std::vector<std::size_t> index(sweeps.size(), 0);
  for (std::size_t n = 0; n < combinations; ++n) {
    CNode tree = root;
    std::vector<SweepAssignment> assignment;
    bool assigned = true;
    for (std::size_t a = 0; a < sweeps.size(); ++a) {
      const CNode& v = sweeps[a].values[index[a]];
      assignment.push_back({sweeps[a].axis.key, node_toml(v), json_text(node_json(v))});
      if (std::string err = assign(tree, sweeps[a].axis.key, v, v.loc); !err.empty()) {
        diags.add(sweeps[a].key_loc, err);
        assigned = false;
      }
    }
    if (assigned) {
      ValidatedPoint p = validator.validate(tree);
      p.config.point = std::move(assignment);
      points.push_back(std::move(p));
    }
    for (std::size_t a = sweeps.size(); a-- > 0;) {
      if (++index[a] < sweeps[a].values.size()) break;
      index[a] = 0;
    }
  }
  return points;
}

}  // namespace labecop::config_detail
