// The model interface every solver plans on. States and observations are rows
// of doubles of fixed length; actions are indices 0..num_actions()-1.
//
// The essential operations below are all a model must give; what lets
// solvers go faster or further is an optional capability (capabilities.hpp,
// docs/architecture.md §Model contract). A model instance is used
// by one thread at a time (it may keep scratch buffers or a physics world);
// the runner and the C ABI create one instance per planner.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/capabilities.hpp"
#include "labecop/params.hpp"
#include "labecop/rng.hpp"

namespace labecop {

struct StepResult {
  double reward = 0.0;
  bool terminal = false;
};

class Model {
 public:
  virtual ~Model() = default;

  // ---- Description -------------------------------------------------------
  virtual std::string name() const = 0;
  virtual int state_dim() const = 0;
  virtual int obs_dim() const = 0;
  virtual int num_actions() const = 0;
  virtual std::string action_name(int action) const = 0;
  virtual double discount() const = 0;
  virtual int max_steps() const = 0;  // default episode length of the problem

  // ---- Dynamics and observations -----------------------------------------
  virtual void sample_initial_state(Rng& rng, std::span<double> s) const = 0;

  // The generative model G(s, a) -> (s', o, r, terminal). s_next and o have
  // state_dim() and obs_dim() values. The terminal flag is the authority on
  // terminality: solvers keep it with what they store.
  virtual StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                          std::span<double> o) const = 0;

  // log Z(s', a, o), natural log, up to a constant that depends only on (a, o).
  // -inf means probability 0. NaN or +inf is a model error.
  virtual double obs_log_density(std::span<const double> s_next, int action,
                                 std::span<const double> o) const = 0;

  // log Z for n states stored row-major in `states` (n * state_dim() values).
  // Default: obs_log_density n times.
  virtual void obs_log_density_batch(std::span<const double> states, int action,
                                     std::span<const double> o, std::span<double> out) const;

  // Whether a state (of a belief the filter gave) is terminal; models that
  // only know terminality from step() return false.
  virtual bool is_terminal(std::span<const double> s) const = 0;

  // False when log Z is constant over states for this action (no re-weighting).
  virtual bool is_observation_informative(int /*action*/) const { return true; }

  // ---- Checks of values from outside -------------------------------------
  // Why s is not one of the model's states, or "" when it is. The C ABI asks
  // before a host's state reaches the model: a discrete model stores indices
  // as doubles, and reading 1e300 or 2.5 as an index is undefined behaviour.
  // Default: every finite vector is a state (the ABI has checked finiteness).
  virtual std::string state_error(std::span<const double> /*s*/) const { return {}; }
  // The same for an observation a host gives a planner: solvers keep it in
  // histories that may read it as an index. (obs_log_density itself must take
  // any finite observation; it returns -inf for one outside the model's set.)
  virtual std::string observation_error(std::span<const double> /*o*/) const { return {}; }

  // ---- Optional capabilities (capabilities.hpp) ----------------------------
  // The model's capability C, or nullptr. Solvers ask once, when they are built.
  template <class C>
  const C* find() const {
    return offers(C::kId) ? dynamic_cast<const C*>(this) : nullptr;
  }
  bool has(Capability c) const;

 protected:
  // Whether an inherited capability is really there (it may depend on the
  // configuration, or on which functions a script or host supplies).
  virtual bool offers(Capability /*c*/) const { return true; }
};

// Builds model instances of one configuration (a scenario with its parameters,
// or a Lua script). Must be safe to call from several threads at once.
class ModelFactory {
 public:
  virtual ~ModelFactory() = default;
  virtual std::unique_ptr<Model> create() const = 0;
};

// Throws Error(model) when a log-density is NaN or +inf (a broken model), so
// bad numbers are reported where they appear instead of poisoning a belief.
double checked_log_density(double value, const Model& model, int action);
void check_log_densities(std::span<const double> values, const Model& model, int action);

// For state_error and observation_error: "" when x is an integer in [lo, hi];
// else "[index] = x is not <meaning> (an integer in lo..hi)".
std::string integer_error(std::size_t index, double x, int lo, int hi, const std::string& meaning);

}  // namespace labecop
