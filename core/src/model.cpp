#include "labecop/model.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "labecop/error.hpp"

namespace labecop {

void Model::obs_log_density_batch(std::span<const double> states, int action,
                                  std::span<const double> o, std::span<double> out) const {
  const auto dim = static_cast<std::size_t>(state_dim());
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = obs_log_density(states.subspan(i * dim, dim), action, o);
}

namespace {

template <class... C>
bool has_capability(const Model& model, Capability c, CapabilityList<C...>) {
  bool found = false;
  ((C::kId == c ? void(found = model.find<C>() != nullptr) : void()), ...);
  return found;
}

}  // namespace

bool Model::has(Capability c) const { return has_capability(*this, c, AllCapabilities{}); }

double checked_log_density(double value, const Model& model, int action) {
  if (std::isnan(value) || value == std::numeric_limits<double>::infinity())
    throw Error(ErrorCode::model, "model '" + model.name() + "' returned log-density " +
                                      (std::isnan(value) ? "NaN" : "+inf") + " for action " +
                                      model.action_name(action));
  return value;
}

void check_log_densities(std::span<const double> values, const Model& model, int action) {
  for (double v : values) checked_log_density(v, model, action);
}

std::string integer_error(std::size_t index, double x, int lo, int hi, const std::string& meaning) {
  if (x >= lo && x <= hi && x == std::floor(x)) return {};
  std::ostringstream out;
  out << '[' << index << "] = " << std::setprecision(17) << x << " is not " << meaning
      << " (an integer in " << lo << ".." << hi << ')';
  return out.str();
}

}  // namespace labecop
