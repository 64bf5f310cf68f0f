// Observation discretisers for the tree solvers that branch on observations
// (POMCP, ABT, DESPOT; docs/solvers.md §Shared.6, decisions J2, J5, J6).
//
// Two parts:
//  * ObservationDiscretiser: the configuration of one planner (kind, cell
//    widths or threshold, the model's normalisation and informativeness).
//    It is immutable after construction, so one instance can serve a whole tree.
//  * ObservationBranches: the observation children of ONE action node. It keeps
//    the keys (grid cells) or representatives (distance) of its children and
//    maps an observation to a child index 0..size()-1 in creation order. The
//    solver keeps its node ids per child with set_child()/child().
//
// Steady state allocates nothing: lookups never allocate, adding a child
// appends to vectors whose capacity survives clear(), so a solver that reuses
// its action-node objects between planning steps stops allocating once warm.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "labecop/model.hpp"
#include "labecop/params.hpp"

namespace labecop {

enum class DiscretiserKind { grid, distance };

struct DiscretiserConfig {
  DiscretiserKind kind = DiscretiserKind::grid;
  // grid: cell width per observation component; one value applies to all.
  std::vector<double> width = {1.0};
  // grid: cell origin per component (one value applies to all); key_k =
  // floor((o_k - origin_k) / width_k).
  std::vector<double> origin = {0.0};
  // distance: two observations share a child when the Euclidean distance of
  // their normalised components is <= threshold.
  double threshold = 0.1;
  // Tests set this to 0 to force every grid cell into one hash bucket (the
  // cell tuple, not the hash, decides equality). Never needed otherwise.
  std::uint64_t hash_mask = ~std::uint64_t{0};
};

class ObservationBranches;

// The distance discretiser scales by observation bounds when the model has them.
inline const CapabilityNeeds kDiscretiserNeeds{{}, {Capability::observation_bounds}};

class ObservationDiscretiser {
 public:
  // Reads obs_dim, observation_bounds and is_observation_informative from the
  // model once. Throws Error(config) for a width list of the wrong length or
  // non-positive widths, or a negative / NaN threshold.
  ObservationDiscretiser(const DiscretiserConfig& config, const Model& model);

  const DiscretiserConfig& config() const { return config_; }
  DiscretiserKind kind() const { return config_.kind; }
  int obs_dim() const { return dim_; }
  bool informative(int action) const { return informative_[static_cast<std::size_t>(action)]; }

  // Grid cell of component k of o (saturated to +-2^62 for huge values).
  std::int64_t cell(std::span<const double> o, int k) const;
  // Component k of o scaled to [0, 1] by the model's bounds when both are
  // finite; unscaled otherwise.
  double normalised(std::span<const double> o, int k) const {
    const auto i = static_cast<std::size_t>(k);
    return (o[i] - offset_[i]) * scale_[i];
  }
  // 64-bit hash of o's grid cell tuple (only a bucket index, never a key).
  std::uint64_t cell_hash(std::span<const double> o) const;
  // The same hash of a stored cell tuple (obs_dim values).
  std::uint64_t tuple_hash(const std::int64_t* cells) const;

 private:
  friend class ObservationBranches;
  DiscretiserConfig config_;
  int dim_ = 0;
  std::vector<double> inv_width_, origin_;
  std::vector<double> offset_, scale_;
  std::vector<bool> informative_;
  double threshold_sq_ = 0.0;
  std::string model_name_;
};

class ObservationBranches {
 public:
  struct Lookup {
    int index = -1;  // child index, creation order; -1 from find() when absent
    bool created = false;
  };

  // The child of observation o after `action` (o has obs_dim values), created
  // when no existing child matches. A non-informative action always maps to
  // the one reserved null child. Throws Error(model) for a NaN component.
  Lookup find_or_add(const ObservationDiscretiser& disc, int action, std::span<const double> o);
  // The same lookup without creating: index -1 when no child matches.
  int find(const ObservationDiscretiser& disc, int action, std::span<const double> o) const;

  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  // The solver's payload of a child (a node id); -1 until set.
  std::int32_t child(int index) const {
    return static_cast<std::int32_t>(data_[static_cast<std::size_t>(index) * stride_]);
  }
  void set_child(int index, std::int32_t id) {
    data_[static_cast<std::size_t>(index) * stride_] = id;
  }
  // Whether child `index` is the reserved null-observation child.
  bool is_null_child(int index) const { return index == null_index_; }

  // Forget all children, keeping the allocated capacity.
  void clear();

 private:
  int find_grid(const ObservationDiscretiser& disc, std::span<const double> o,
                std::uint64_t hash) const;
  int find_distance(const ObservationDiscretiser& disc, std::span<const double> o) const;
  int append(const ObservationDiscretiser& disc);
  void insert_into_table(std::uint64_t hash, int index);
  void rebuild_table(const ObservationDiscretiser& disc);
  const std::int64_t* key(int index) const {
    return data_.data() + static_cast<std::size_t>(index) * stride_ + 1;
  }

  // One record of 1 + obs_dim words per child: the payload, then the key (grid:
  // the cell tuple; distance: the normalised representative, bit-cast). Kept
  // this compact because a tree holds one of these per action node.
  std::vector<std::int64_t> data_;
  // Grid children beyond a few get an open-addressing table of (index + 1),
  // 0 = empty; capacity is a power of two, at most half full.
  std::vector<std::uint32_t> table_;
  std::int32_t count_ = 0;
  std::int32_t null_index_ = -1;
  std::uint32_t stride_ = 1;
};

// The discretisation.* parameters (kind, width, threshold) every branching
// solver declares, bound to DiscretiserConfig's fields; a solver's binder
// takes them in with group() (the harness sweeps the granularity per problem).
const ParamBinder<DiscretiserConfig>& discretisation_params();

}  // namespace labecop
