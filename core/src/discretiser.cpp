#include "labecop/discretiser.hpp"

#include <bit>
#include <cmath>
#include <limits>

#include "labecop/error.hpp"
#include "labecop/rng.hpp"

namespace labecop {

namespace {

// Up to this many grid children a linear scan beats hashing; beyond it the
// node builds its table (LightDark's root can have ~100 cells at width 1).
constexpr int kLinearLimit = 8;
constexpr double kCellLimit = 4611686018427387904.0;  // 2^62

void check_observation(std::span<const double> o, const ObservationDiscretiser& disc,
                       const std::string& model_name) {
  if (static_cast<int>(o.size()) != disc.obs_dim())
    throw Error(ErrorCode::invalid, "observation has " + std::to_string(o.size()) +
                                        " values, the model '" + model_name + "' has " +
                                        std::to_string(disc.obs_dim()));
  for (double x : o)
    if (std::isnan(x))
      throw Error(ErrorCode::model, "model '" + model_name + "' emitted a NaN observation");
}

}  // namespace

ObservationDiscretiser::ObservationDiscretiser(const DiscretiserConfig& config, const Model& model)
    : config_(config), dim_(model.obs_dim()), model_name_(model.name()) {
  const auto dim = static_cast<std::size_t>(dim_);
  auto per_component = [&](const std::vector<double>& values, const char* what) {
    if (values.size() == 1) return std::vector<double>(dim, values[0]);
    if (values.size() != dim)
      throw Error(ErrorCode::config, std::string("discretisation.") + what + " has " +
                                         std::to_string(values.size()) +
                                         " values; give one, or one per observation component (" +
                                         std::to_string(dim) + ")");
    return values;
  };
  if (config.kind == DiscretiserKind::grid) {
    const std::vector<double> width = per_component(config.width, "width");
    inv_width_.resize(dim);
    for (std::size_t k = 0; k < dim; ++k) {
      if (!(width[k] > 0.0) || !std::isfinite(width[k]))
        throw Error(ErrorCode::config, "discretisation.width must be positive and finite");
      inv_width_[k] = 1.0 / width[k];
    }
    origin_ = per_component(config.origin, "origin");
  } else {
    if (!(config.threshold >= 0.0))
      throw Error(ErrorCode::config, "discretisation.threshold must be >= 0");
    threshold_sq_ = config.threshold * config.threshold;
  }
  std::vector<double> lo(dim, -std::numeric_limits<double>::infinity()),
      hi(dim, std::numeric_limits<double>::infinity());
  if (const auto* bounds = model.find<ObservationBounds>()) bounds->observation_bounds(lo, hi);
  offset_.assign(dim, 0.0);
  scale_.assign(dim, 1.0);
  for (std::size_t k = 0; k < dim; ++k)
    if (std::isfinite(lo[k]) && std::isfinite(hi[k]) && hi[k] > lo[k]) {
      offset_[k] = lo[k];
      scale_[k] = 1.0 / (hi[k] - lo[k]);
    }
  informative_.resize(static_cast<std::size_t>(model.num_actions()));
  for (int a = 0; a < model.num_actions(); ++a)
    informative_[static_cast<std::size_t>(a)] = model.is_observation_informative(a);
}

std::int64_t ObservationDiscretiser::cell(std::span<const double> o, int k) const {
  const auto i = static_cast<std::size_t>(k);
  const double c = std::floor((o[i] - origin_[i]) * inv_width_[i]);
  // Saturate instead of overflowing; ±inf observations land in the end cells.
  if (c >= kCellLimit) return static_cast<std::int64_t>(kCellLimit);
  if (c <= -kCellLimit) return -static_cast<std::int64_t>(kCellLimit);
  return static_cast<std::int64_t>(c);
}

namespace {

constexpr std::uint64_t kHashSeed = 0x51ed270b27d4a8c1ULL;

std::int64_t bits_of(double x) { return std::bit_cast<std::int64_t>(x); }
double double_of(std::int64_t x) { return std::bit_cast<double>(x); }

}  // namespace

std::uint64_t ObservationDiscretiser::cell_hash(std::span<const double> o) const {
  std::uint64_t h = kHashSeed;
  for (int k = 0; k < dim_; ++k) h = splitmix64(h ^ static_cast<std::uint64_t>(cell(o, k)));
  return h & config_.hash_mask;
}

std::uint64_t ObservationDiscretiser::tuple_hash(const std::int64_t* cells) const {
  std::uint64_t h = kHashSeed;
  for (int k = 0; k < dim_; ++k) h = splitmix64(h ^ static_cast<std::uint64_t>(cells[k]));
  return h & config_.hash_mask;
}

void ObservationBranches::clear() {
  data_.clear();
  table_.clear();
  count_ = 0;
  null_index_ = -1;
}

int ObservationBranches::append(const ObservationDiscretiser& disc) {
  stride_ = static_cast<std::uint32_t>(disc.dim_) + 1;
  data_.resize(data_.size() + stride_, 0);
  const int index = count_++;
  set_child(index, -1);
  return index;
}

int ObservationBranches::find_grid(const ObservationDiscretiser& disc, std::span<const double> o,
                                   std::uint64_t hash) const {
  const int dim = disc.dim_;
  auto matches = [&](int index) {
    if (index == null_index_) return false;
    const std::int64_t* stored = key(index);
    for (int k = 0; k < dim; ++k)
      if (stored[k] != disc.cell(o, k)) return false;
    return true;
  };
  if (table_.empty()) {
    for (int i = 0; i < count_; ++i)
      if (matches(i)) return i;
    return -1;
  }
  const std::size_t mask = table_.size() - 1;
  for (std::size_t slot = hash & mask;; slot = (slot + 1) & mask) {
    const std::uint32_t entry = table_[slot];
    if (entry == 0) return -1;
    if (matches(static_cast<int>(entry - 1))) return static_cast<int>(entry - 1);
  }
}

int ObservationBranches::find_distance(const ObservationDiscretiser& disc,
                                       std::span<const double> o) const {
  const int dim = disc.dim_;
  int best = -1;
  double limit = disc.threshold_sq_;  // a candidate must be within tau and beat the best so far
  for (int i = 0; i < count_; ++i) {
    if (i == null_index_) continue;
    const std::int64_t* rep = key(i);
    double sq = 0.0;
    for (int k = 0; k < dim && sq <= limit; ++k) {
      const double d = disc.normalised(o, k) - double_of(rep[k]);
      sq += d * d;
    }
    // Strictly closer than the best so far: the earliest representative wins a tie.
    if (sq <= limit && (best < 0 || sq < limit)) {
      best = i;
      limit = sq;
    }
  }
  return best;
}

int ObservationBranches::find(const ObservationDiscretiser& disc, int action,
                              std::span<const double> o) const {
  if (!disc.informative(action)) return null_index_;
  check_observation(o, disc, disc.model_name_);
  if (disc.kind() == DiscretiserKind::grid) return find_grid(disc, o, disc.cell_hash(o));
  return find_distance(disc, o);
}

void ObservationBranches::insert_into_table(std::uint64_t hash, int index) {
  const std::size_t mask = table_.size() - 1;
  std::size_t slot = hash & mask;
  while (table_[slot] != 0) slot = (slot + 1) & mask;
  table_[slot] = static_cast<std::uint32_t>(index + 1);
}

void ObservationBranches::rebuild_table(const ObservationDiscretiser& disc) {
  std::size_t capacity = 16;
  while (capacity < 2 * static_cast<std::size_t>(count_)) capacity *= 2;
  table_.assign(capacity, 0);
  for (int i = 0; i < count_; ++i)
    if (i != null_index_) insert_into_table(disc.tuple_hash(key(i)), i);
}

ObservationBranches::Lookup ObservationBranches::find_or_add(const ObservationDiscretiser& disc,
                                                             int action,
                                                             std::span<const double> o) {
  if (!disc.informative(action)) {
    if (null_index_ >= 0) return {null_index_, false};
    null_index_ = append(disc);  // its key stays zero and is never compared
    return {null_index_, true};
  }
  check_observation(o, disc, disc.model_name_);
  if (disc.kind() == DiscretiserKind::grid) {
    const std::uint64_t hash = disc.cell_hash(o);
    const int found = find_grid(disc, o, hash);
    if (found >= 0) return {found, false};
    const int index = append(disc);
    std::int64_t* cells = data_.data() + static_cast<std::size_t>(index) * stride_ + 1;
    for (int k = 0; k < disc.dim_; ++k) cells[k] = disc.cell(o, k);
    if (!table_.empty() && 2 * static_cast<std::size_t>(count_) <= table_.size())
      insert_into_table(hash, index);
    else if (count_ > kLinearLimit)
      rebuild_table(disc);
    return {index, true};
  }
  const int found = find_distance(disc, o);
  if (found >= 0) return {found, false};
  const int index = append(disc);
  std::int64_t* rep = data_.data() + static_cast<std::size_t>(index) * stride_ + 1;
  for (int k = 0; k < disc.dim_; ++k) rep[k] = bits_of(disc.normalised(o, k));
  return {index, true};
}

const ParamBinder<DiscretiserConfig>& discretisation_params() {
  static const ParamBinder<DiscretiserConfig> binder =
      ParamBinder<DiscretiserConfig>()
          .choice(&DiscretiserConfig::kind, "discretisation.kind",
                  {{"grid", DiscretiserKind::grid}, {"distance", DiscretiserKind::distance}},
                  "how observations become tree branches: a grid of cells, or a Euclidean "
                  "distance threshold against each branch's first observation")
          .real_list(&DiscretiserConfig::width, "discretisation.width",
                     "grid cell width per observation component (one value applies to all)", 1e-300)
          .real(&DiscretiserConfig::threshold, "discretisation.threshold",
                "distance threshold, in observation units scaled to [0, 1] by the model's "
                "observation bounds (unscaled components where a bound is infinite)",
                0.0);
  return binder;
}

}  // namespace labecop
