#include "schema.hpp"

#include <algorithm>
#include <limits>

#include "diagnostics.hpp"
#include "labecop/belief.hpp"

namespace labecop::config_detail {

const std::vector<std::string> kRootKeys = {"schema",   "model",      "solver",
                                            "planning", "experiment", "sweep"};

// The [planning] and [experiment] keys, bound to the settings structs of
// config.hpp: their initialisers are the one place a default is written.
const ParamBinder<PlanningSettings>& planning_params() {
  static const ParamBinder<PlanningSettings> binder =
      ParamBinder<PlanningSettings>()
          .real(&PlanningSettings::time_s, "time_s",
                "wall-clock planning budget per step in seconds; 0 = none", 0.0, 1e9)
          .integer(&PlanningSettings::episodes, "episodes",
                   "episode (simulation) budget per step; 0 = none", 0)
          .integer(&PlanningSettings::particles, "particles", "particles of the SIR belief filter",
                   1, static_cast<std::int64_t>(kMaxParticles))
          .integer(&PlanningSettings::rejuvenation_moves, "rejuvenation_moves",
                   "MH moves per hidden component that rejuvenate the real belief after each "
                   "resampling, for models with belief rejuvenation (Passage); 0 = plain SIR",
                   0, kMaxRejuvenationMoves);
  return binder;
}

const ParamBinder<ExperimentSettings>& experiment_params() {
  static const ParamBinder<ExperimentSettings> binder =
      ParamBinder<ExperimentSettings>()
          .integer(&ExperimentSettings::runs, "runs",
                   "number of runs (episodes of the real problem) per solver", 1, 1000000000)
          .integer(&ExperimentSettings::seed, "seed",
                   "experiment seed; run i uses derive_seed(seed, i)", 0)
          .integer(&ExperimentSettings::threads, "threads", "worker threads; 0 = all cores", 0,
                   4096)
          .integer(&ExperimentSettings::max_steps, "max_steps",
                   "steps per run; 0 = the model's default", 0, std::numeric_limits<int>::max())
          .string(&ExperimentSettings::output, "output",
                  "per-run result file (.jsonl or .csv); empty = none");
  return binder;
}

const ParamTable& planning_table() { return planning_params().table(); }
const ParamTable& experiment_table() { return experiment_params().table(); }

namespace {

std::vector<std::string> names_of(const ParamTable& t) {
  std::vector<std::string> out;
  for (const auto& s : t) out.push_back(s.name);
  return out;
}

// Where a key that is misplaced belongs, for a hint.
std::string home_of(const std::string& key, const std::string& here) {
  struct Home {
    const char* section;
    std::vector<std::string> keys;
  };
  static const std::vector<Home> homes = {
      {"[planning]", names_of(planning_table())},
      {"[experiment]", names_of(experiment_table())},
      {"[model]", {"scenario", "script", "host", "params"}},
      {"[[solver]]", {"name", "label"}},
      {"[[sweep]]", {"key", "values"}},
  };
  for (const auto& h : homes)
    if (h.section != here && std::find(h.keys.begin(), h.keys.end(), key) != h.keys.end())
      return h.section;
  return {};
}

}  // namespace

std::string unknown_key_message(const std::string& key, const std::string& where,
                                const std::vector<std::string>& valid) {
  std::string msg = "unknown key '" + key + "' in " + where;
  if (auto guess = closest_name(key, valid)) msg += "; did you mean '" + *guess + "'?";
  const std::string home = home_of(key, where);
  if (!home.empty()) msg += "; '" + key + "' belongs in " + home;
  msg += " (valid keys: " + quoted_list(valid) + ")";
  return msg;
}

}  // namespace labecop::config_detail
