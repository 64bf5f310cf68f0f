#include "labecop/discretiser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "labecop/error.hpp"

using namespace labecop;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Only what the discretiser reads: obs_dim, bounds, informativeness.
class ObsModel final : public Model, public ObservationBounds {
 public:
  ObsModel(int dim, std::vector<double> lo, std::vector<double> hi, int uninformative = -1)
      : dim_(dim), lo_(std::move(lo)), hi_(std::move(hi)), uninformative_(uninformative) {}
  std::string name() const override { return "obs_model"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return dim_; }
  int num_actions() const override { return 2; }
  std::string action_name(int a) const override { return std::to_string(a); }
  double discount() const override { return 0.9; }
  int max_steps() const override { return 10; }
  void sample_initial_state(Rng&, std::span<double> s) const override { s[0] = 0; }
  StepResult step(std::span<const double>, int, Rng&, std::span<double> sn,
                  std::span<double> o) const override {
    sn[0] = 0;
    for (auto& x : o) x = 0;
    return {};
  }
  double obs_log_density(std::span<const double>, int, std::span<const double>) const override {
    return 0.0;
  }
  bool is_terminal(std::span<const double>) const override { return false; }
  bool is_observation_informative(int a) const override { return a != uninformative_; }
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override {
    for (int k = 0; k < dim_; ++k) {
      lo[static_cast<std::size_t>(k)] = lo_[static_cast<std::size_t>(k)];
      hi[static_cast<std::size_t>(k)] = hi_[static_cast<std::size_t>(k)];
    }
  }

 private:
  int dim_;
  std::vector<double> lo_, hi_;
  int uninformative_;
};

DiscretiserConfig grid(std::vector<double> width, std::uint64_t mask = ~std::uint64_t{0}) {
  DiscretiserConfig c;
  c.kind = DiscretiserKind::grid;
  c.width = std::move(width);
  c.hash_mask = mask;
  return c;
}

DiscretiserConfig distance(double tau) {
  DiscretiserConfig c;
  c.kind = DiscretiserKind::distance;
  c.threshold = tau;
  return c;
}

}  // namespace

TEST(GridDiscretiser, CellsAreFloorsIncludingNegatives) {
  ObsModel m(1, {-kInf}, {kInf});
  ObservationDiscretiser d(grid({0.5}), m);
  auto cell = [&](double x) { return d.cell(std::span<const double>(&x, 1), 0); };
  EXPECT_EQ(cell(0.0), 0);
  EXPECT_EQ(cell(0.49), 0);
  EXPECT_EQ(cell(0.5), 1);
  EXPECT_EQ(cell(-0.01), -1);
  EXPECT_EQ(cell(-0.5), -1);
  EXPECT_EQ(cell(-0.51), -2);
  EXPECT_EQ(cell(-1e300), -(std::int64_t{1} << 62));  // saturated, no overflow
  EXPECT_EQ(cell(kInf), std::int64_t{1} << 62);

  ObservationBranches b;
  const double xs[] = {0.1, 0.4, -0.1, -0.4, 0.6, -0.6, -0.45};
  std::vector<int> idx;
  for (double x : xs) idx.push_back(b.find_or_add(d, 0, std::span<const double>(&x, 1)).index);
  EXPECT_EQ(idx, (std::vector<int>{0, 0, 1, 1, 2, 3, 1}));
  EXPECT_EQ(b.size(), 4);
  const double absent = 7.3;
  EXPECT_EQ(b.find(d, 0, std::span<const double>(&absent, 1)), -1);
  EXPECT_EQ(b.size(), 4);  // find() never creates
}

TEST(GridDiscretiser, MultiDimensionalCellsWithPerComponentWidths) {
  ObsModel m(2, {-kInf, -kInf}, {kInf, kInf});
  ObservationDiscretiser d(grid({1.0, 10.0}), m);
  ObservationBranches b;
  auto add = [&](double x, double y) {
    const double o[2] = {x, y};
    return b.find_or_add(d, 0, o);
  };
  EXPECT_EQ(add(0.5, 5.0).index, 0);
  EXPECT_TRUE(add(0.5, -5.0).created);  // same x cell, other y cell
  EXPECT_EQ(add(0.9, 9.9).index, 0);    // same cell (0, 0)
  EXPECT_EQ(add(-0.5, 5.0).index, 2);   // cell (-1, 0)
  EXPECT_EQ(add(0.1, -0.1).index, 1);   // cell (0, -1)
  EXPECT_FALSE(add(0.1, -0.1).created);
  EXPECT_EQ(b.size(), 3);
  // A single width applies to every component; a wrong-length list is rejected.
  ObservationDiscretiser one(grid({2.0}), m);
  const double o[2] = {3.9, -0.1};
  EXPECT_EQ(one.cell(o, 0), 1);
  EXPECT_EQ(one.cell(o, 1), -1);
  EXPECT_THROW(ObservationDiscretiser(grid({1.0, 2.0, 3.0}), m), Error);
  EXPECT_THROW(ObservationDiscretiser(grid({0.0}), m), Error);
}

TEST(GridDiscretiser, DistinctCellsNeverMergeEvenWithEqualHashes) {
  ObsModel m(2, {-kInf, -kInf}, {kInf, kInf});
  // hash_mask 0: every cell hashes to 0, so the table's buckets all collide and
  // only the stored cell tuple can tell cells apart.
  for (std::uint64_t mask : {std::uint64_t{0}, ~std::uint64_t{0}}) {
    ObservationDiscretiser d(grid({1.0}, mask), m);
    ObservationBranches b;
    // 200 children: well past the linear-scan limit, so the hash table is used.
    for (int i = 0; i < 20; ++i)
      for (int j = -5; j < 5; ++j) {
        const double o[2] = {i + 0.5, j + 0.25};
        const auto r = b.find_or_add(d, 0, o);
        ASSERT_TRUE(r.created) << i << "," << j;
        ASSERT_EQ(r.index, i * 10 + (j + 5));
        b.set_child(r.index, 1000 + r.index);
      }
    ASSERT_EQ(b.size(), 200);
    for (int i = 0; i < 20; ++i)
      for (int j = -5; j < 5; ++j) {
        const double o[2] = {i + 0.75, j + 0.9};  // other points in the same cells
        const int index = b.find(d, 0, o);
        ASSERT_EQ(index, i * 10 + (j + 5));
        ASSERT_EQ(b.child(index), 1000 + index);
        ASSERT_FALSE(b.find_or_add(d, 0, o).created);
      }
    // Cells whose tuples are permutations of each other stay distinct.
    const double p[2] = {3.5, 4.5}, q[2] = {4.5, 3.5};
    const int ip = b.find_or_add(d, 0, p).index, iq = b.find_or_add(d, 0, q).index;
    EXPECT_NE(ip, iq);
  }
  // With the real hash, neighbouring cells land in different 64-bit hashes.
  ObservationDiscretiser d(grid({1.0}), m);
  std::set<std::uint64_t> hashes;
  for (int i = -50; i < 50; ++i)
    for (int j = -50; j < 50; ++j) {
      const double o[2] = {i + 0.5, j + 0.5};
      hashes.insert(d.cell_hash(o));
    }
  EXPECT_EQ(hashes.size(), 10000u);
}

TEST(DistanceDiscretiser, NearestRepresentativeWithinThreshold) {
  ObsModel m(1, {-kInf}, {kInf});  // unbounded: no scaling
  ObservationDiscretiser d(distance(1.0), m);
  ObservationBranches b;
  auto add = [&](double x) { return b.find_or_add(d, 0, std::span<const double>(&x, 1)); };
  EXPECT_EQ(add(0.0).index, 0);
  EXPECT_EQ(add(1.0).index, 0);   // exactly tau: merged (<=)
  EXPECT_TRUE(add(1.5).created);  // 1.5 > tau from 0: new child, representative 1.5
  EXPECT_EQ(b.size(), 2);
  // Representatives never move: 0.9 then 0.1 still map to child 0 (0 is the
  // representative), while 0.8 is nearer 1.5 (0.7) than 0 (0.8): child 1.
  EXPECT_EQ(add(0.1).index, 0);
  EXPECT_EQ(add(0.8).index, 1);
  EXPECT_EQ(add(0.7).index, 0);  // 0.7 from 0, 0.8 from 1.5
  EXPECT_EQ(add(2.6).index, 2);  // 1.1 from 1.5: a new child
  EXPECT_EQ(add(-1.0).index, 0);
  EXPECT_EQ(add(-1.01).index, 3);
  EXPECT_EQ(b.size(), 4);
}

TEST(DistanceDiscretiser, TieGoesToTheEarliestRepresentative) {
  ObsModel m(2, {-kInf, -kInf}, {kInf, kInf});
  ObservationDiscretiser d(distance(1.5), m);
  ObservationBranches b;
  const double r0[2] = {0, 0}, r1[2] = {2, 0}, r2[2] = {1, 2};
  EXPECT_EQ(b.find_or_add(d, 0, r1).index, 0);
  EXPECT_EQ(b.find_or_add(d, 0, r0).index, 1);
  EXPECT_EQ(b.find_or_add(d, 0, r2).index, 2);
  // (1, 0) is at distance 1 from both r1 (created first) and r0.
  const double mid[2] = {1, 0};
  EXPECT_EQ(b.find_or_add(d, 0, mid).index, 0);
  // (1, 1) is at sqrt(2) from r0 and r1 and 1 from r2: nearest wins over earliest.
  const double up[2] = {1, 1};
  EXPECT_EQ(b.find_or_add(d, 0, up).index, 2);
}

TEST(DistanceDiscretiser, ComponentsAreScaledByFiniteBounds) {
  // Component 0 spans [0, 100], component 1 is unbounded above: unscaled.
  ObsModel m(2, {0.0, -1.0}, {100.0, kInf});
  ObservationDiscretiser d(distance(0.1), m);
  const double o[2] = {50.0, 3.0};
  EXPECT_DOUBLE_EQ(d.normalised(o, 0), 0.5);
  EXPECT_DOUBLE_EQ(d.normalised(o, 1), 3.0);
  ObservationBranches b;
  const double a[2] = {10.0, 0.0}, near[2] = {19.0, 0.0}, far[2] = {21.0, 0.0},
               off[2] = {10.0, 0.11};
  EXPECT_EQ(b.find_or_add(d, 0, a).index, 0);
  EXPECT_EQ(b.find_or_add(d, 0, near).index, 0);  // 0.09 in scaled units
  EXPECT_TRUE(b.find_or_add(d, 0, far).created);  // 0.11
  EXPECT_TRUE(b.find_or_add(d, 0, off).created);  // unscaled 0.11
  EXPECT_EQ(b.size(), 3);
  // Grid widths are in raw units even when bounds are finite.
  ObservationDiscretiser g(grid({10.0}), m);
  EXPECT_EQ(g.cell(a, 0), 1);
}

TEST(Discretiser, NonInformativeActionMapsToOneReservedChild) {
  ObsModel m(1, {-kInf}, {kInf}, /*uninformative=*/1);
  for (const auto& config : {grid({1.0}), distance(0.5)}) {
    ObservationDiscretiser d(config, m);
    ObservationBranches b;
    const double x = 3.0, y = -40.0;
    EXPECT_EQ(b.find(d, 1, std::span<const double>(&x, 1)), -1);
    const auto first = b.find_or_add(d, 1, std::span<const double>(&x, 1));
    EXPECT_TRUE(first.created);
    EXPECT_TRUE(b.is_null_child(first.index));
    const auto second = b.find_or_add(d, 1, std::span<const double>(&y, 1));
    EXPECT_FALSE(second.created);
    EXPECT_EQ(second.index, first.index);
    // A NaN observation is accepted there (never read), rejected elsewhere.
    const double nan = std::nan("");
    EXPECT_EQ(b.find_or_add(d, 1, std::span<const double>(&nan, 1)).index, first.index);
    EXPECT_THROW(b.find_or_add(d, 0, std::span<const double>(&nan, 1)), Error);
    EXPECT_EQ(b.size(), 1);
    b.clear();
    EXPECT_TRUE(b.empty());
    EXPECT_EQ(b.find(d, 1, std::span<const double>(&x, 1)), -1);
  }
}

TEST(Discretiser, ParamsRoundTrip) {
  const ParamTable& table = discretisation_params().table();
  ASSERT_EQ(table.size(), 3u);
  Params p;
  p.set("discretisation.kind", std::string("distance"));
  p.set("discretisation.threshold", 0.25);
  p.set("discretisation.width", 2.0);  // a single number is a list of one
  const DiscretiserConfig c = discretisation_params().options(p.resolved(table, "test"));
  EXPECT_EQ(c.kind, DiscretiserKind::distance);
  EXPECT_EQ(c.threshold, 0.25);
  EXPECT_EQ(c.width, std::vector<double>{2.0});
  const DiscretiserConfig def = discretisation_params().options(Params{}.resolved(table, "test"));
  EXPECT_EQ(def.kind, DiscretiserKind::grid);
  EXPECT_EQ(def.width, std::vector<double>{1.0});
  Params bad;
  bad.set("discretisation.width", std::vector<double>{1.0, -1.0});
  EXPECT_THROW(bad.resolved(table, "test"), Error);
}
