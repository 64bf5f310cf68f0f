#include "rock_sample/preferred_actions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "rock_sample/rock_sample.hpp"

namespace labecop {

namespace {

// Silver & Veness's limits: a rock read five times, or whose net reading is
// two either way, is not worth another CHECK.
constexpr int kMaxChecks = 5;
constexpr int kClearNetReading = 2;

struct RockEntry {
  bool collected;
  int net, checks;
};

RockEntry rock_entry(std::span<const double> summary, std::size_t rock) {
  const std::size_t i = 2 + 3 * rock;
  return {summary[i] != 0.0, static_cast<int>(summary[i + 1]), static_cast<int>(summary[i + 2])};
}

}  // namespace

RockSamplePreferredActions::RockSamplePreferredActions(int size, std::pair<int, int> start,
                                                       std::vector<std::pair<int, int>> rocks)
    : size_(size), start_(start), rocks_(std::move(rocks)) {}

int RockSamplePreferredActions::rock_at(int x, int y) const {
  for (std::size_t i = 0; i < rocks_.size(); ++i)
    if (rocks_[i] == std::make_pair(x, y)) return static_cast<int>(i);
  return -1;
}

void RockSamplePreferredActions::start(std::span<double> summary) const {
  std::fill(summary.begin(), summary.end(), 0.0);
  summary[0] = start_.first;
  summary[1] = start_.second;
}

void RockSamplePreferredActions::extend(std::span<double> summary, int action,
                                        std::span<const double> o) const {
  const int x = static_cast<int>(summary[0]), y = static_cast<int>(summary[1]);
  switch (action) {
    case RockSample::kNorth:
      if (y + 1 < size_) summary[1] = y + 1;
      break;
    case RockSample::kEast:
      if (x + 1 < size_) summary[0] = x + 1;
      break;
    case RockSample::kSouth:
      if (y > 0) summary[1] = y - 1;
      break;
    case RockSample::kWest:
      if (x > 0) summary[0] = x - 1;
      break;
    case RockSample::kSample: {
      const int rock = rock_at(x, y);
      if (rock >= 0) summary[2 + 3 * static_cast<std::size_t>(rock)] = 1.0;
      break;
    }
    default: {
      const std::size_t i = 2 + 3 * static_cast<std::size_t>(action - RockSample::kFirstCheck);
      summary[i + 1] += o[0] == RockSample::kGood ? 1.0 : -1.0;
      summary[i + 2] += 1.0;
    }
  }
}

int RockSamplePreferredActions::preferred_actions(std::span<const double> summary,
                                                  std::span<int> out) const {
  const int x = static_cast<int>(summary[0]), y = static_cast<int>(summary[1]);
  const int here = rock_at(x, y);
  if (here >= 0) {
    const RockEntry e = rock_entry(summary, static_cast<std::size_t>(here));
    if (!e.collected && e.net > 0) {
      out[0] = RockSample::kSample;
      return 1;
    }
  }
  bool all_bad = true, north = false, south = false, east = false, west = false;
  for (std::size_t i = 0; i < rocks_.size(); ++i) {
    const RockEntry e = rock_entry(summary, i);
    if (e.collected || e.net < 0) continue;
    all_bad = false;
    north = north || rocks_[i].second > y;
    south = south || rocks_[i].second < y;
    east = east || rocks_[i].first > x;
    west = west || rocks_[i].first < x;
  }
  if (all_bad) {
    out[0] = RockSample::kEast;
    return 1;
  }
  int n = 0;
  if (north && y + 1 < size_) out[static_cast<std::size_t>(n++)] = RockSample::kNorth;
  if (east) out[static_cast<std::size_t>(n++)] = RockSample::kEast;
  if (south && y > 0) out[static_cast<std::size_t>(n++)] = RockSample::kSouth;
  if (west && x > 0) out[static_cast<std::size_t>(n++)] = RockSample::kWest;
  for (std::size_t i = 0; i < rocks_.size(); ++i) {
    const RockEntry e = rock_entry(summary, i);
    if (!e.collected && e.checks < kMaxChecks && std::abs(e.net) < kClearNetReading)
      out[static_cast<std::size_t>(n++)] = RockSample::kFirstCheck + static_cast<int>(i);
  }
  return n;
}

int RockSamplePreferredActions::legal_actions(std::span<const double> summary,
                                              std::span<int> out) const {
  const int x = static_cast<int>(summary[0]), y = static_cast<int>(summary[1]);
  int n = 0;
  const auto add = [&](int a) { out[static_cast<std::size_t>(n++)] = a; };
  if (y + 1 < size_) add(RockSample::kNorth);
  add(RockSample::kEast);
  if (y > 0) add(RockSample::kSouth);
  if (x > 0) add(RockSample::kWest);
  const int here = rock_at(x, y);
  if (here >= 0 && !rock_entry(summary, static_cast<std::size_t>(here)).collected)
    add(RockSample::kSample);
  for (std::size_t i = 0; i < rocks_.size(); ++i)
    if (!rock_entry(summary, i).collected) add(RockSample::kFirstCheck + static_cast<int>(i));
  return n;
}

}  // namespace labecop
