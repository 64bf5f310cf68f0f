// Host models of the C ABI: a labecop::Model over a table of C callbacks.
// Every callback's status and numbers are checked where they come back, so a
// failing host becomes an Error(model) naming the callback, never bad numbers
// inside a solver.
#include "callback_model.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "handles.hpp"
#include "internal.hpp"

using namespace lbc_detail;
using labecop::Error;
using labecop::ErrorCode;

namespace {

// A NaN with a payload no arithmetic produces, to see whether a host wrote a row.
const double kGuard = std::bit_cast<double>(std::uint64_t{0x7ff4c0ffee0ddba1});

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// The message a failing callback left with lbc_callback_set_error.
thread_local std::string callback_message;

std::string take_callback_message() {
  std::string m;
  m.swap(callback_message);
  return m;
}

// What every instance of one lbc_model_create_callbacks shares: the table,
// its copied strings and arrays, the host's payload and the mutex that
// serialises calls on a shared payload.
struct HostTable {
  lbc_model_callbacks cb{};
  std::string name;
  std::vector<std::string> action_names;
  std::vector<bool> informative;
  std::vector<double> obs_lo, obs_hi;  // empty: unbounded
  void* payload = nullptr;
  mutable std::mutex mutex;
};

// It inherits every capability a host can supply; offers() says which the
// host's table really has (a callback set, or a fact given).
class CallbackModel final : public labecop::Model,
                            public labecop::GaussianObservation,
                            public labecop::LeafHeuristic,
                            public labecop::RolloutPolicy,
                            public labecop::ObservationBounds,
                            public labecop::ConsistentStateSampler,
                            public labecop::DeterministicTransitions,
                            public labecop::RewardBounds,
                            public labecop::DespotUpperBound,
                            public labecop::ParticleLowerBound {
 public:
  explicit CallbackModel(std::shared_ptr<const HostTable> table)
      : table_(std::move(table)), cb_(table_->cb) {
    if (cb_.payload_clone) {
      std::lock_guard<std::mutex> lock(table_->mutex);
      payload_ = cb_.payload_clone(table_->payload);
      if (!payload_) fail("payload_clone", "returned NULL");
    } else {
      payload_ = table_->payload;
    }
  }
  ~CallbackModel() override {
    if (!cb_.payload_clone || !payload_) return;
    std::lock_guard<std::mutex> lock(table_->mutex);
    cb_.payload_free(payload_);
  }
  CallbackModel(const CallbackModel&) = delete;
  CallbackModel& operator=(const CallbackModel&) = delete;

  std::string name() const override { return table_->name; }
  int state_dim() const override { return cb_.state_dim; }
  int obs_dim() const override { return cb_.obs_dim; }
  int num_actions() const override { return cb_.num_actions; }
  std::string action_name(int action) const override {
    if (action < 0 || action >= cb_.num_actions)
      throw Error(ErrorCode::invalid, "bad action index " + std::to_string(action));
    return table_->action_names[static_cast<std::size_t>(action)];
  }
  double discount() const override { return cb_.discount; }
  int max_steps() const override { return cb_.max_steps; }

  void sample_initial_state(labecop::Rng& rng, std::span<double> s) const override {
    lbc_rng view{&rng, nullptr};
    call("sample_initial_state",
         [&] { return cb_.sample_initial_state(payload_, &view, s.data()); });
    check_finite("sample_initial_state", "state", s);
  }

  labecop::StepResult step(std::span<const double> s, int action, labecop::Rng& rng,
                           std::span<double> s_next, std::span<double> o) const override {
    lbc_rng view{&rng, nullptr};
    double reward = 0.0;
    int terminal = 0;
    call("step", [&] {
      return cb_.step(payload_, s.data(), action, &view, s_next.data(), o.data(), &reward,
                      &terminal);
    });
    if (!std::isfinite(reward)) fail("step", "gave reward " + number_text(reward));
    check_finite("step", "next_state", s_next);
    check_finite("step", "obs", o);
    return {reward, terminal != 0};
  }

  double obs_log_density(std::span<const double> s_next, int action,
                         std::span<const double> o) const override {
    double value = 0.0;
    call("obs_log_density",
         [&] { return cb_.obs_log_density(payload_, s_next.data(), action, o.data(), &value); });
    check_density("obs_log_density", value);
    return value;
  }

  void obs_log_density_batch(std::span<const double> states, int action, std::span<const double> o,
                             std::span<double> out) const override {
    if (cb_.obs_log_density_batch) {
      call("obs_log_density_batch", [&] {
        return cb_.obs_log_density_batch(payload_, states.data(), out.size(), action, o.data(),
                                         out.data());
      });
      for (double v : out) check_density("obs_log_density_batch", v);
      return;
    }
    // One lock for the whole batch rather than one per state.
    const auto dim = static_cast<std::size_t>(cb_.state_dim);
    call("obs_log_density", [&] {
      for (std::size_t i = 0; i < out.size(); ++i)
        if (int rc =
                cb_.obs_log_density(payload_, states.data() + i * dim, action, o.data(), &out[i]))
          return rc;
      return 0;
    });
    for (double v : out) check_density("obs_log_density", v);
  }

  bool predict_gaussian_observation(std::span<const double> s_next, int action,
                                    std::span<double> mean, std::span<double> std) const override {
    int is_gaussian = 0;
    call("predict_gaussian_observation", [&] {
      return cb_.predict_gaussian_observation(payload_, s_next.data(), action, mean.data(),
                                              std.data(), &is_gaussian);
    });
    if (!is_gaussian) return false;
    check_finite("predict_gaussian_observation", "mean", mean);
    for (double sd : std)
      if (!(sd > 0.0) || !std::isfinite(sd))
        fail("predict_gaussian_observation", "gave std " + number_text(sd) + " (must be > 0)");
    return true;
  }

  bool is_terminal(std::span<const double> s) const override {
    if (!cb_.is_terminal) return false;
    int terminal = 0;
    call("is_terminal", [&] { return cb_.is_terminal(payload_, s.data(), &terminal); });
    return terminal != 0;
  }

  bool is_observation_informative(int action) const override {
    return table_->informative[static_cast<std::size_t>(action)];
  }

  double heuristic(std::span<const double> s, int a_prev, int depth) const override {
    return checked_value("heuristic", [&](double* v) {
      return cb_.heuristic(payload_, s.data(), a_prev, depth, v);
    });
  }

  int rollout_action(std::span<const double> s, labecop::Rng& rng) const override {
    lbc_rng view{&rng, nullptr};
    int action = -1;
    call("rollout_action", [&] { return cb_.rollout_action(payload_, s.data(), &view, &action); });
    if (action < -1 || action >= cb_.num_actions)
      fail("rollout_action", "gave action " + std::to_string(action) + " (valid: -1 .. " +
                                 std::to_string(cb_.num_actions - 1) + ")");
    return action;
  }

  void observation_bounds(std::span<double> lo, std::span<double> hi) const override {
    std::copy(table_->obs_lo.begin(), table_->obs_lo.end(), lo.begin());
    std::copy(table_->obs_hi.begin(), table_->obs_hi.end(), hi.begin());
  }

  std::size_t sample_consistent_states(int action, std::span<const double> o, std::size_t n,
                                       labecop::Rng& rng, std::span<double> out) const override {
    lbc_rng view{&rng, nullptr};
    std::size_t written = 0;
    // The host writes through a raw pointer: one guard row past the n asked
    // for catches a host that writes more rows than it claims (depletion is
    // rare, so the copy costs nothing that matters).
    const auto dim = static_cast<std::size_t>(cb_.state_dim);
    std::vector<double> rows((n + 1) * dim, kGuard);
    call("sample_consistent_states", [&] {
      return cb_.sample_consistent_states(payload_, action, o.data(), n, &view, rows.data(),
                                          &written);
    });
    const bool guard_intact = std::all_of(rows.end() - static_cast<std::ptrdiff_t>(dim), rows.end(),
                                          [](double x) { return same_bits(x, kGuard); });
    if (written > n || !guard_intact)
      fail("sample_consistent_states", (written > n ? "wrote " + std::to_string(written) + " states"
                                                    : std::string("wrote past its buffer")) +
                                           ", more than the " + std::to_string(n) + " asked for");
    check_finite("sample_consistent_states", "states",
                 std::span<const double>(rows).first(written * dim));
    std::copy_n(rows.begin(), static_cast<std::ptrdiff_t>(written * dim), out.begin());
    return written;
  }

  void reward_bounds(double& r_min, double& r_max) const override {
    r_min = cb_.reward_min;
    r_max = cb_.reward_max;
  }

  double despot_upper_bound(std::span<const double> s) const override {
    return checked_value("despot_upper_bound",
                         [&](double* v) { return cb_.despot_upper_bound(payload_, s.data(), v); });
  }

  double particle_lower_bound(std::span<const double> s) const override {
    return checked_value("particle_lower_bound", [&](double* v) {
      return cb_.particle_lower_bound(payload_, s.data(), v);
    });
  }
  int particle_lower_bound_action() const override { return cb_.particle_lower_bound_action; }

 protected:
  bool offers(labecop::Capability c) const override {
    using labecop::Capability;
    switch (c) {
      case Capability::gaussian_observation:
        return cb_.predict_gaussian_observation != nullptr;
      case Capability::leaf_heuristic:
        return cb_.heuristic != nullptr;
      case Capability::rollout_policy:
        return cb_.rollout_action != nullptr;
      case Capability::observation_bounds:
        return !table_->obs_lo.empty();
      case Capability::consistent_states:
        return cb_.sample_consistent_states != nullptr;
      case Capability::deterministic_transitions:
        return cb_.deterministic_transitions != 0;
      case Capability::reward_bounds:
        return cb_.has_reward_bounds != 0;
      case Capability::despot_upper_bound:
        return cb_.despot_upper_bound != nullptr;
      case Capability::particle_lower_bound:
        return cb_.particle_lower_bound != nullptr;
      default:
        return false;
    }
  }

 private:
  // Runs one callback (serialised when the payload is shared) and turns a
  // nonzero status into an Error naming it.
  template <class Fn>
  void call(const char* callback, Fn&& fn) const {
    int rc = 0;
    if (cb_.payload_clone) {
      rc = fn();
    } else {
      std::lock_guard<std::mutex> lock(table_->mutex);
      rc = fn();
    }
    if (rc != 0) {
      const std::string message = take_callback_message();
      fail(callback, "returned " + std::to_string(rc) + (message.empty() ? "" : ": " + message));
    }
  }

  template <class Fn>
  double checked_value(const char* callback, Fn&& fn) const {
    double value = 0.0;
    call(callback, [&] { return fn(&value); });
    if (!std::isfinite(value)) fail(callback, "gave value " + number_text(value));
    return value;
  }

  [[noreturn]] void fail(const char* callback, const std::string& what) const {
    throw Error(ErrorCode::model,
                "host model '" + table_->name + "': callback " + callback + " " + what);
  }

  void check_density(const char* callback, double value) const {
    if (std::isnan(value) || value == std::numeric_limits<double>::infinity())
      fail(callback, "gave log-density " + number_text(value) + " (NaN and +inf are invalid)");
  }

  void check_finite(const char* callback, const char* what, std::span<const double> values) const {
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]))
        fail(callback, std::string("gave a non-finite ") + what + " value " +
                           number_text(values[i]) + " at index " + std::to_string(i));
  }

  static std::string number_text(double x) {
    if (std::isnan(x)) return "NaN";
    if (std::isinf(x)) return x > 0 ? "+inf" : "-inf";
    return std::to_string(x);
  }

  std::shared_ptr<const HostTable> table_;
  const lbc_model_callbacks& cb_;
  void* payload_ = nullptr;
};

class CallbackModelFactory final : public labecop::ModelFactory {
 public:
  explicit CallbackModelFactory(std::shared_ptr<const HostTable> table)
      : table_(std::move(table)) {}
  std::unique_ptr<labecop::Model> create() const override {
    return std::make_unique<CallbackModel>(table_);
  }

 private:
  std::shared_ptr<const HostTable> table_;
};

[[noreturn]] void bad_table(const std::string& what) {
  throw Error(ErrorCode::invalid, "lbc_model_create_callbacks: " + what);
}

void check_table(const lbc_model_callbacks& cb) {
  if (cb.struct_size < sizeof(lbc_model_callbacks))
    bad_table("struct_size " + std::to_string(cb.struct_size) +
              " is not a size lbc_model_callbacks_init sets; call it first");
  if (cb.struct_size > sizeof(lbc_model_callbacks))
    bad_table("struct_size " + std::to_string(cb.struct_size) +
              " is newer than this library's lbc_model_callbacks (" +
              std::to_string(sizeof(lbc_model_callbacks)) + " bytes)");
  if (!cb.name || !*cb.name) bad_table("name is NULL or empty");
  if (cb.state_dim <= 0) bad_table("state_dim must be > 0, not " + std::to_string(cb.state_dim));
  if (cb.obs_dim <= 0) bad_table("obs_dim must be > 0, not " + std::to_string(cb.obs_dim));
  if (cb.num_actions <= 0)
    bad_table("num_actions must be > 0, not " + std::to_string(cb.num_actions));
  if (!(cb.discount > 0.0 && cb.discount <= 1.0))
    bad_table("discount must be in (0, 1], not " + std::to_string(cb.discount));
  if (cb.max_steps <= 0) bad_table("max_steps must be > 0, not " + std::to_string(cb.max_steps));
  if (!cb.sample_initial_state) bad_table("the required callback sample_initial_state is NULL");
  if (!cb.step) bad_table("the required callback step is NULL");
  if (!cb.obs_log_density) bad_table("the required callback obs_log_density is NULL");
  if (cb.payload_clone && !cb.payload_free)
    bad_table("payload_clone is set but payload_free is NULL");
  if (cb.has_reward_bounds && !(std::isfinite(cb.reward_min) && std::isfinite(cb.reward_max) &&
                                cb.reward_min <= cb.reward_max))
    bad_table("reward_min and reward_max must be finite with reward_min <= reward_max");
  if (cb.particle_lower_bound_action < 0 || cb.particle_lower_bound_action >= cb.num_actions)
    bad_table("particle_lower_bound_action " + std::to_string(cb.particle_lower_bound_action) +
              " is out of range 0.." + std::to_string(cb.num_actions - 1));
  if ((cb.observation_lo == nullptr) != (cb.observation_hi == nullptr))
    bad_table("observation_lo and observation_hi must both be set or both be NULL");
}

std::shared_ptr<HostTable> copy_table(const lbc_model_callbacks& cb, void* payload) {
  auto t = std::make_shared<HostTable>();
  t->cb = cb;
  t->name = cb.name;
  t->cb.name = nullptr;  // the copies below replace the host's pointers
  t->cb.action_names = nullptr;
  t->cb.observation_informative = nullptr;
  t->cb.observation_lo = t->cb.observation_hi = nullptr;
  const auto actions = static_cast<std::size_t>(cb.num_actions);
  for (std::size_t a = 0; a < actions; ++a) {
    const char* given = cb.action_names ? cb.action_names[a] : nullptr;
    if (cb.action_names && !given) bad_table("action_names[" + std::to_string(a) + "] is NULL");
    std::string action_name = given ? std::string(given) : std::to_string(a);
    if (!given) action_name.insert(action_name.begin(), 'a');
    t->action_names.push_back(std::move(action_name));
    t->informative.push_back(!cb.observation_informative || cb.observation_informative[a] != 0);
  }
  if (cb.observation_lo) {
    const auto dim = static_cast<std::size_t>(cb.obs_dim);
    t->obs_lo.assign(cb.observation_lo, cb.observation_lo + dim);
    t->obs_hi.assign(cb.observation_hi, cb.observation_hi + dim);
  }
  t->payload = payload;
  return t;
}

}  // namespace

namespace lbc_detail {

std::shared_ptr<const labecop::ModelFactory> make_callback_factory(const lbc_model_callbacks& cb,
                                                                   void* payload) {
  check_table(cb);
  return std::make_shared<CallbackModelFactory>(copy_table(cb, payload));
}

}  // namespace lbc_detail

extern "C" {

LBC_API int lbc_model_callbacks_init(lbc_model_callbacks* cb, size_t size) {
  return init_struct("lbc_model_callbacks_init", cb, size);
}

LBC_API int lbc_model_create_callbacks(lbc_model** out, const lbc_model_callbacks* cb,
                                       void* payload) {
  return guard([&] {
    if (!out) return invalid("lbc_model_create_callbacks: out is NULL");
    *out = nullptr;
    if (int s = check_struct("lbc_model_create_callbacks", cb, "cb")) return s;
    std::unique_ptr<lbc_model> m(new lbc_model);
    m->factory = make_callback_factory(*cb, payload);
    m->instance = m->factory->create();
    *out = m.release();
    return LBC_OK;
  });
}

LBC_API void lbc_callback_set_error(const char* message) {
  try {
    callback_message = message ? message : "";
  } catch (...) {
    // Out of memory: the error is still reported, without the message.
  }
}

}  // extern "C"
