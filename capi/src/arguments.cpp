// Validation of caller-supplied numbers shared by the entry points: the C ABI
// refuses NaN and infinities in states and observations, and counts beyond
// the limits an experiment file has, before they reach the engine.
#include <cmath>
#include <string>

#include "internal.hpp"
#include "labecop/belief.hpp"
#include "labecop/model.hpp"

namespace lbc_detail {

int check_finite(const char* fn, const char* arg, const double* values, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isfinite(values[i])) continue;
    const char* what = std::isnan(values[i]) ? "NaN" : values[i] > 0 ? "+inf" : "-inf";
    return invalid(std::string(fn) + ": " + arg + "[" + std::to_string(i) + "] is " + what +
                   "; the values must be finite");
  }
  return LBC_OK;
}

int check_states(const char* fn, const char* arg, const labecop::Model& m, const double* values,
                 std::size_t n_rows) {
  const auto dim = static_cast<std::size_t>(m.state_dim());
  if (int s = check_finite(fn, arg, values, n_rows * dim)) return s;
  for (std::size_t i = 0; i < n_rows; ++i) {
    const std::string why = m.state_error({values + i * dim, dim});
    if (why.empty()) continue;
    const std::string row = n_rows > 1 ? " row " + std::to_string(i) + ": state" : "";
    return invalid(std::string(fn) + ": " + arg + row + why);
  }
  return LBC_OK;
}

int check_observation(const char* fn, const char* arg, const labecop::Model& m, const double* obs) {
  const auto dim = static_cast<std::size_t>(m.obs_dim());
  if (int s = check_finite(fn, arg, obs, dim)) return s;
  const std::string why = m.observation_error({obs, dim});
  return why.empty() ? LBC_OK : invalid(std::string(fn) + ": " + arg + why);
}

int check_particle_count(const char* fn, std::size_t n_particles) {
  if (n_particles == 0) return invalid(std::string(fn) + ": n_particles must be at least 1");
  if (n_particles > labecop::kMaxParticles)
    return invalid(std::string(fn) + ": n_particles = " + std::to_string(n_particles) +
                   " is more than the limit of " + std::to_string(labecop::kMaxParticles) +
                   " (the maximum of [planning] particles)");
  return LBC_OK;
}

}  // namespace lbc_detail
