// Passage's rejuvenation of the real belief (docs/passage.md §Rejuvenation;
// docs/solvers.md §Shared.2): resample-move (Gilks & Berzuini 2001) with a
// Gaussian random-walk Metropolis-Hastings kernel per obstacle centre.
//
// Motion is deterministic from the known start, so the real history fixes the
// robot's path, and the posterior over the obstacles factorises:
//   p(c_i | h) ∝ prior(c_i) · Π_scans N(o_t,i; ‖p_t − c_i‖, σ(‖p_t − c_i‖)²)
//                · [no survived move's swept box overlaps obstacle i].
// Each factor is exact and cheap, so the MH ratio is exact: the kernel leaves
// the posterior invariant, whatever the proposal scale.
#include <algorithm>
#include <cmath>
#include <limits>

#include "labecop/belief.hpp"
#include "labecop/error.hpp"
#include "passage/passage.hpp"

namespace labecop {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// The optimal random-walk scale for a 2-D Gaussian target, 2.38/√d times its
// standard deviation (Roberts, Gelman & Gilks 1997).
constexpr double kScaleFactor = 1.6829;
}  // namespace

void Passage::replay_history(std::span<const int> actions, std::span<const double> observations,
                             RejuvenationScratch& h) const {
  const auto m = static_cast<std::size_t>(num_obstacles_);
  if (observations.size() != actions.size() * m)
    throw Error(ErrorCode::invalid, "passage rejuvenate: observations do not match the actions");
  h.scan_x.clear();
  h.scan_y.clear();
  h.scan_obs.clear();
  h.moves.clear();
  double x = config_.start_x, y = config_.start_y;
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const int a = actions[t];
    if (a < 0 || a >= num_actions())
      throw Error(ErrorCode::invalid, "passage rejuvenate: bad action index " + std::to_string(a));
    if (a == kScan) {
      h.scan_x.push_back(x);
      h.scan_y.push_back(y);
      h.scan_obs.insert(h.scan_obs.end(), observations.begin() + static_cast<long>(t * m),
                        observations.begin() + static_cast<long>((t + 1) * m));
      continue;
    }
    const passage::MoveDelta d = passage::kSlotDelta[slot_of_action(a)];
    const double x_next = x + d.di * config_.step_length, y_next = y + d.dj * config_.step_length;
    h.moves.push_back(passage::swept_box(config_.robot_half_width, x, y, x_next, y_next));
    x = x_next;
    y = y_next;
  }
}

double Passage::obstacle_log_target(int i, double ox, double oy,
                                    const RejuvenationScratch& h) const {
  const auto u = static_cast<std::size_t>(i);
  if (ox < config_.obstacle_x_min[u] || ox > config_.obstacle_x_max[u] ||
      oy < config_.obstacle_y_min[u] || oy > config_.obstacle_y_max[u])
    return kNegInf;  // outside the uniform prior
  for (const passage::Box& b : h.moves)
    if (passage::box_hits_obstacle(b, config_.obstacle_half_width, ox, oy)) return kNegInf;
  const auto m = static_cast<std::size_t>(num_obstacles_);
  double lt = 0.0;
  for (std::size_t k = 0; k < h.scan_x.size(); ++k) {
    const double dx = h.scan_x[k] - ox, dy = h.scan_y[k] - oy;
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double sd = noise_sigma(dist);
    const double z = (h.scan_obs[k * m + u] - dist) / sd;
    lt += -0.5 * z * z - std::log(sd);
  }
  return lt;
}

void Passage::rejuvenate(ParticleBelief& belief, std::span<const int> actions,
                         std::span<const double> observations, int moves, Rng& rng) const {
  if (moves <= 0 || belief.empty()) return;
  RejuvenationScratch& h = rejuvenation_scratch_;
  replay_history(actions, observations, h);
  const std::size_t n = belief.size();
  const std::size_t status = status_index();
  for (int i = 0; i < num_obstacles_; ++i) {
    const auto kx = static_cast<std::size_t>(2 + 2 * i), ky = kx + 1;
    const auto u = static_cast<std::size_t>(i);
    // The proposal's scale from the particles' spread (adaptive resample-move,
    // Chopin 2002): fixed before any move, so each move is an exact MH step.
    double sx = 0.0, sy = 0.0, mx = 0.0, my = 0.0, count = 0.0;
    for (std::size_t p = 0; p < n; ++p) {
      const auto s = belief.state(p);
      if (s[status] != kAlive) continue;
      count += 1.0;
      const double dx = s[kx] - mx, dy = s[ky] - my;
      mx += dx / count;
      my += dy / count;
      sx += dx * (s[kx] - mx);
      sy += dy * (s[ky] - my);
    }
    if (count == 0.0) return;
    const double wx = config_.obstacle_x_max[u] - config_.obstacle_x_min[u];
    const double wy = config_.obstacle_y_max[u] - config_.obstacle_y_min[u];
    // A depleted cloud underestimates the posterior's width, hence the floor
    // at the sensor's best precision; the cap keeps proposals near the prior.
    const double floor = 0.5 * config_.noise_sigma0;
    const double px = std::clamp(kScaleFactor * std::sqrt(sx / count), floor, std::max(floor, wx));
    const double py = std::clamp(kScaleFactor * std::sqrt(sy / count), floor, std::max(floor, wy));
    for (std::size_t p = 0; p < n; ++p) {
      const std::span<double> s = belief.state(p);
      if (s[status] != kAlive) continue;
      double ox = s[kx], oy = s[ky];
      double lt = obstacle_log_target(i, ox, oy, h);
      for (int step = 0; step < moves; ++step) {
        // Two MH steps per move: a random walk, which explores a mode, and an
        // independence proposal from the uniform prior (whose density cancels
        // in the ratio), which can jump between the modes a SCAN leaves (the
        // two sides of an arc around the robot's column).
        for (int kind = 0; kind < 2; ++kind) {
          const double cx =
              kind == 0 ? ox + px * rng.normal() : config_.obstacle_x_min[u] + wx * rng.uniform();
          const double cy =
              kind == 0 ? oy + py * rng.normal() : config_.obstacle_y_min[u] + wy * rng.uniform();
          const double lc = obstacle_log_target(i, cx, cy, h);
          if (lc == kNegInf) continue;
          // A particle outside the support (after a last-resort update) moves
          // to the first candidate inside it.
          if (lt == kNegInf || std::log(rng.uniform()) < lc - lt) {
            ox = cx;
            oy = cy;
            lt = lc;
          }
        }
      }
      s[kx] = ox;
      s[ky] = oy;
    }
  }
}

}  // namespace labecop
