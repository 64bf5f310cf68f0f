// Planners of the C ABI: a solver, its own model instance and the SIR belief.
#include <cmath>
#include <memory>

#include "factories.hpp"
#include "labecop/config.hpp"

using namespace lbc_detail;

namespace {

int need_belief(const lbc_planner* p, const char* fn) {
  if (!p->agent.has_belief())
    return invalid(std::string(fn) + ": the planner has no belief yet; call lbc_planner_reset");
  return LBC_OK;
}

// The budget's own problems first, so a NaN time is reported as such and not
// as a budget without limits. time_s has the range of [planning] time_s.
int check_budget(const lbc_budget& b) {
  const std::string fn = "lbc_planner_plan: budget ";
  if (std::isnan(b.time_s)) return invalid(fn + "time_s is NaN; give seconds in [0, 1e9]");
  if (b.time_s < 0.0 || b.time_s > 1e9)
    return invalid(fn + "time_s = " + std::to_string(b.time_s) +
                   " is outside [0, 1e9] seconds (0 = no time limit)");
  if (b.episodes < 0)
    return invalid(fn + "episodes = " + std::to_string(b.episodes) +
                   " is negative (0 = no episode limit)");
  if (b.steps_left < 0)
    return invalid(fn + "steps_left = " + std::to_string(b.steps_left) +
                   " is negative (0 = the model's max_steps)");
  if (b.time_s == 0.0 && b.episodes == 0)
    return invalid("lbc_planner_plan: the budget sets neither time_s nor episodes");
  return LBC_OK;
}

}  // namespace

extern "C" {

LBC_API int lbc_planner_create(lbc_planner** out, const lbc_model* model, const char* solver,
                               const char* toml_params, uint64_t seed) {
  return guard([&] {
    if (!out) return invalid("lbc_planner_create: out is NULL");
    *out = nullptr;
    if (!model || !solver) return invalid("lbc_planner_create: model or solver is NULL");
    const labecop::SolverInfo& info = solver_named(solver);
    const labecop::Params params = labecop::parse_params_toml(
        toml_params ? toml_params : "", info.params, "params of solver " + info.name);
    return make_planner(out, *model, info, params, seed);
  });
}

LBC_API void lbc_planner_free(lbc_planner* planner) { delete planner; }

LBC_API int lbc_planner_reset(lbc_planner* planner, size_t n_particles) {
  return guard([&] {
    if (!planner) return invalid("lbc_planner_reset: planner is NULL");
    if (int s = check_particle_count("lbc_planner_reset", n_particles)) return s;
    // A fresh model instance and solver for every run, as the experiment
    // runner gives each run: nothing a script keeps in its globals reaches the
    // next run. The first run draws from the seed's planner stream, as a
    // runner run with that seed does; run k > 0 from a stream derived from it
    // and k, so runs on one planner share no random numbers.
    std::unique_ptr<labecop::Model> instance = planner->factory->create();
    const std::uint64_t seed = planner->resets == 0
                                   ? planner->planner_seed
                                   : labecop::derive_seed(planner->planner_seed, planner->resets);
    std::unique_ptr<labecop::Planner> solver =
        registry().make_planner(planner->solver, *instance, planner->params, seed);
    ++planner->resets;
    planner->agent.reset(n_particles, std::move(instance), std::move(solver));
    return LBC_OK;
  });
}

LBC_API int lbc_planner_set_belief(lbc_planner* planner, const double* states, size_t n_particles,
                                   const double* log_weights) {
  return guard([&] {
    if (!planner || !states) return invalid("lbc_planner_set_belief: planner or states is NULL");
    if (int s = check_particle_count("lbc_planner_set_belief", n_particles)) return s;
    const auto dim = static_cast<std::size_t>(planner->agent.model().state_dim());
    if (int s = check_states("lbc_planner_set_belief", "states", planner->agent.model(), states,
                             n_particles))
      return s;
    bool any_finite = false;
    for (std::size_t i = 0; log_weights && i < n_particles; ++i) {
      if (std::isnan(log_weights[i]) || log_weights[i] == INFINITY)
        return invalid("lbc_planner_set_belief: log_weights[" + std::to_string(i) + "] is " +
                       (std::isnan(log_weights[i]) ? "NaN" : "+inf") +
                       "; a log-weight is finite or -inf");
      any_finite = any_finite || std::isfinite(log_weights[i]);
    }
    if (log_weights && !any_finite)
      return invalid("lbc_planner_set_belief: every log-weight is -inf");
    labecop::ParticleBelief b(static_cast<int>(dim));
    b.reserve(n_particles);
    for (std::size_t i = 0; i < n_particles; ++i)
      b.push_back({states + i * dim, dim}, log_weights ? log_weights[i] : 0.0);
    planner->agent.set_belief(std::move(b));
    return LBC_OK;
  });
}

LBC_API int lbc_budget_init(lbc_budget* budget, size_t size) {
  return init_struct("lbc_budget_init", budget, size);
}

LBC_API int lbc_planner_plan(lbc_planner* planner, const lbc_budget* budget, int* action) {
  return guard([&] {
    if (!planner || !action) return invalid("lbc_planner_plan: planner or action is NULL");
    if (int s = check_struct("lbc_planner_plan", budget, "budget")) return s;
    if (int s = need_belief(planner, "lbc_planner_plan")) return s;
    if (int s = check_budget(*budget)) return s;
    *action =
        planner->agent.plan(labecop::Budget{budget->time_s, budget->episodes}, budget->steps_left);
    return LBC_OK;
  });
}

LBC_API int lbc_planner_update(lbc_planner* planner, int action, const double* obs,
                               size_t obs_len) {
  return guard([&] {
    if (!planner || !obs) return invalid("lbc_planner_update: planner or obs is NULL");
    if (int s = need_belief(planner, "lbc_planner_update")) return s;
    const labecop::Model& m = planner->agent.model();
    if (action < 0 || action >= m.num_actions())
      return invalid("lbc_planner_update: action " + std::to_string(action) +
                     " is out of range 0.." + std::to_string(m.num_actions() - 1));
    if (obs_len != static_cast<std::size_t>(m.obs_dim()))
      return invalid("lbc_planner_update: obs has " + std::to_string(obs_len) +
                     " values; the model's observations have " + std::to_string(m.obs_dim()));
    if (int s = check_observation("lbc_planner_update", "obs", m, obs)) return s;
    const std::span<const double> o(obs, obs_len);
    // The ABI is not told whether the real system terminated: a caller stops
    // updating when its episode ends.
    const labecop::SirReport& report = planner->agent.update(action, o);
    if (report.depleted && log_enabled(LBC_LOG_WARNING))
      log(LBC_LOG_WARNING,
          std::string("belief depleted after action ") + m.action_name(action) +
              (report.observation_ignored ? "; the observation was ignored" : "; recovered"));
    return LBC_OK;
  });
}

LBC_API int lbc_plan_stats_init(lbc_plan_stats* stats, size_t size) {
  if (int s = init_struct("lbc_plan_stats_init", stats, size)) return s;
  stats->action = -1;
  return LBC_OK;
}

LBC_API int lbc_planner_get_stats(const lbc_planner* planner, lbc_plan_stats* stats, double* root_q,
                                  double* root_weight, size_t capacity) {
  return guard([&] {
    if (!planner) return invalid("lbc_planner_get_stats: planner is NULL");
    if (int s = check_struct("lbc_planner_get_stats", stats, "stats")) return s;
    const int n = planner->agent.model().num_actions();
    stats->num_actions = n;
    if (!planner->agent.has_planned()) {
      stats->action = -1;
      stats->episodes = stats->terminal_samples = 0;
      stats->plan_time_s = 0.0;
      stats->max_depth_reached = 0;
      stats->fallback_action = 0;
      if (has_field(stats, &lbc_plan_stats::reused_episodes)) stats->reused_episodes = 0;
      for (std::size_t a = 0; a < capacity && a < static_cast<std::size_t>(n); ++a) {
        if (root_q) root_q[a] = NAN;
        if (root_weight) root_weight[a] = 0.0;
      }
      return LBC_OK;
    }
    const labecop::PlanStats& s = planner->agent.last_stats();
    stats->action = s.action;
    stats->episodes = s.episodes;
    stats->terminal_samples = s.terminal_samples;
    stats->plan_time_s = s.plan_time_s;
    stats->max_depth_reached = s.max_depth_reached;
    stats->fallback_action = s.fallback_action ? 1 : 0;
    // A version-1 caller's struct ends before the field: nothing past its struct_size is written.
    if (has_field(stats, &lbc_plan_stats::reused_episodes))
      stats->reused_episodes = s.reused_episodes;
    if ((root_q || root_weight) && capacity < static_cast<std::size_t>(n))
      return set_error(LBC_EBUFSIZE, "lbc_planner_get_stats: capacity " + std::to_string(capacity) +
                                         " < num_actions " + std::to_string(n));
    for (std::size_t a = 0; a < static_cast<std::size_t>(n); ++a) {
      if (root_q) root_q[a] = a < s.root_q.size() ? s.root_q[a] : NAN;
      if (root_weight) root_weight[a] = a < s.root_weight.size() ? s.root_weight[a] : 0.0;
    }
    return LBC_OK;
  });
}

LBC_API int lbc_belief_info_init(lbc_belief_info* info, size_t size) {
  return init_struct("lbc_belief_info_init", info, size);
}

LBC_API int lbc_planner_belief_info(const lbc_planner* planner, lbc_belief_info* info) {
  return guard([&] {
    if (!planner) return invalid("lbc_planner_belief_info: planner is NULL");
    if (int s = check_struct("lbc_planner_belief_info", info, "info")) return s;
    if (int s = need_belief(planner, "lbc_planner_belief_info")) return s;
    const labecop::ParticleBelief& b = planner->agent.belief();
    info->particles = b.size();
    info->state_dim = b.state_dim();
    info->ess = b.effective_sample_size();
    info->depleted = planner->agent.last_report().depleted ? 1 : 0;
    info->observation_ignored = planner->agent.last_report().observation_ignored ? 1 : 0;
    return LBC_OK;
  });
}

LBC_API int lbc_planner_belief_particles(const lbc_planner* planner, double* states,
                                         size_t states_capacity, double* log_weights,
                                         size_t weights_capacity, size_t* n_particles) {
  return guard([&] {
    if (!planner) return invalid("lbc_planner_belief_particles: planner is NULL");
    if (int s = need_belief(planner, "lbc_planner_belief_particles")) return s;
    const labecop::ParticleBelief& b = planner->agent.belief();
    const std::size_t n = b.size();
    if (n_particles) *n_particles = n;
    const std::size_t values = b.states().size();
    if ((states && states_capacity < values) || (log_weights && weights_capacity < n))
      return set_error(LBC_EBUFSIZE, "lbc_planner_belief_particles: " + std::to_string(n) +
                                         " particles need " + std::to_string(values) +
                                         " state values and " + std::to_string(n) + " weights");
    if (states) std::copy(b.states().begin(), b.states().end(), states);
    if (log_weights) std::copy(b.log_weights().begin(), b.log_weights().end(), log_weights);
    return LBC_OK;
  });
}

}  // extern "C"
