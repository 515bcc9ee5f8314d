// RockSample(n, k): see rocksample.hpp.
#include "agr/rocksample.hpp"

#include <cmath>
#include <stdexcept>

namespace agr {

RockSample::RockSample(int size, int rocks, double half_efficiency_distance, uint64_t layout_seed)
    : size_(size), half_distance_(half_efficiency_distance) {
  if (size < 2 || size > 64) throw std::invalid_argument("size: must lie in [2, 64]");
  if (rocks < 1 || rocks > 32) throw std::invalid_argument("rocks: must lie in [1, 32]");
  if (half_efficiency_distance <= 0) throw std::invalid_argument("half_efficiency_distance: must be > 0");
  if (size == 7 && rocks == 8) {
    start_ = {0, 3};
    rocks_ = {{2, 0}, {0, 1}, {3, 1}, {6, 3}, {2, 4}, {3, 4}, {5, 5}, {1, 6}};
  } else if (size == 11 && rocks == 11) {
    start_ = {0, 5};
    rocks_ = {{0, 3}, {0, 7}, {1, 8}, {2, 4}, {3, 3}, {3, 8}, {4, 3}, {5, 8}, {6, 1}, {9, 3}, {9, 9}};
  } else {
    if (rocks > size * size) throw std::invalid_argument("rocks: more rocks than cells");
    start_ = {0, size / 2};
    Rng rng(layout_seed);
    while (static_cast<int>(rocks_.size()) < rocks) {
      const std::pair<int, int> cell{static_cast<int>(rng.below(static_cast<uint32_t>(size))),
                                     static_cast<int>(rng.below(static_cast<uint32_t>(size)))};
      bool taken = cell == start_;
      for (const auto& r : rocks_) taken = taken || r == cell;
      if (!taken) rocks_.push_back(cell);
    }
  }
}

int RockSample::rock_at(int x, int y) const {
  for (size_t r = 0; r < rocks_.size(); ++r)
    if (rocks_[r].first == x && rocks_[r].second == y) return static_cast<int>(r);
  return -1;
}

void RockSample::sample_initial(State& s, Rng& rng) const {
  s = State{};
  s.x = static_cast<int8_t>(start_.first);
  s.y = static_cast<int8_t>(start_.second);
  const uint32_t all = num_rocks() == 32 ? 0xFFFFFFFFu : (1u << num_rocks()) - 1u;
  s.valuable = static_cast<uint32_t>(rng.next()) & all;
}

uint64_t RockSample::check(const State& s, int rock, Rng& rng) const {
  const auto [rx, ry] = rocks_[static_cast<size_t>(rock)];
  const double distance = std::hypot(rx - s.x, ry - s.y);
  const double efficiency = 0.5 * (1.0 + std::pow(2.0, -distance / half_distance_));
  const bool good = (s.valuable >> rock) & 1u;
  const bool correct = rng.bernoulli(efficiency);
  return (good == correct) ? kGood : kBad;
}

StepResult RockSample::step(State& s, int action, Rng& rng) const {
  StepResult out;
  out.observation = kNothing;
  switch (action) {
    case kNorth:
      if (s.y + 1 < size_) ++s.y; else out.reward = -100.0;
      break;
    case kSouth:
      if (s.y > 0) --s.y; else out.reward = -100.0;
      break;
    case kWest:
      if (s.x > 0) --s.x; else out.reward = -100.0;
      break;
    case kEast:
      if (s.x + 1 < size_) {
        ++s.x;
      } else {
        out.reward = 10.0;
        out.terminal = true;
      }
      break;
    case kSample: {
      const int rock = rock_at(s.x, s.y);
      if (rock >= 0 && !((s.collected >> rock) & 1u)) {
        s.collected |= 1u << rock;
        out.reward = ((s.valuable >> rock) & 1u) ? 10.0 : -10.0;
        s.valuable &= ~(1u << rock);  // a sampled rock is no longer valuable
      } else {
        out.reward = -100.0;
      }
      break;
    }
    default:
      out.observation = check(s, action - kFirstCheck, rng);
  }
  return out;
}

bool RockSample::local_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const {
  const int rock = static_cast<int>(rng.below(static_cast<uint32_t>(num_rocks())));
  if ((s.collected >> rock) & 1u) return false;  // a collected rock's value is known
  s.valuable ^= 1u << rock;
  if (last_action >= kFirstCheck) return check(s, last_action - kFirstCheck, rng) == last_obs;
  return true;
}

int RockSample::rollout_actions(const State& s, int* out) const {
  int count = 0;
  if (s.y + 1 < size_) out[count++] = kNorth;
  out[count++] = kEast;
  if (s.y > 0) out[count++] = kSouth;
  if (s.x > 0) out[count++] = kWest;
  const int rock = rock_at(s.x, s.y);
  if (rock >= 0 && !((s.collected >> rock) & 1u)) out[count++] = kSample;
  for (int r = 0; r < num_rocks(); ++r)
    if (!((s.collected >> r) & 1u)) out[count++] = kFirstCheck + r;
  return count;
}

}  // namespace agr

namespace agr {

uint64_t RockSample::legal_actions(const State& s) const {
  int actions[64];
  const int count = rollout_actions(s, actions);
  uint64_t mask = 0;
  for (int i = 0; i < count; ++i) mask |= 1ull << actions[i];
  return mask;
}

}  // namespace agr
