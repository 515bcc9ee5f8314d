// RockSample(n, k) (Smith & Simmons 2004), the classic POMCP benchmark: a rover on an
// n×n grid knows where k rocks lie but not which are valuable. It can move, sample
// the rock under it (+10 valuable, −10 not), check a rock with a sensor whose accuracy
// falls with distance, and leave through the east edge (+10, terminal). Moving off
// the grid elsewhere, or sampling where there is nothing to sample, costs −100.
//
// It exists to show that the planners are domain-generic: the same Pomcp<D> runs it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "agr/domain.hpp"
#include "agr/rng.hpp"

namespace agr {

struct RockState {
  int8_t x = 0;
  int8_t y = 0;
  uint32_t valuable = 0;
  uint32_t collected = 0;
};

class RockSample {
 public:
  using State = RockState;
  static constexpr bool kHasShaping = false;
  enum Move : int { kNorth = 0, kEast = 1, kSouth = 2, kWest = 3, kSample = 4, kFirstCheck = 5 };
  enum Answer : uint64_t { kNothing = 0, kGood = 1, kBad = 2 };

  // The standard instances (7, 8) and (11, 11) use the published rock layouts; other
  // sizes place rocks pseudo-randomly from `layout_seed`.
  RockSample(int size, int rocks, double half_efficiency_distance = 20.0, uint64_t layout_seed = 0);

  int size() const { return size_; }
  int num_rocks() const { return static_cast<int>(rocks_.size()); }
  int num_actions() const { return kFirstCheck + num_rocks(); }
  double discount(int /*action*/) const { return 0.95; }
  int rock_at(int x, int y) const;
  std::pair<int, int> rock_position(int r) const { return rocks_[static_cast<size_t>(r)]; }

  void sample_initial(State& s, Rng& rng) const;
  StepResult step(State& s, int action, Rng& rng) const;
  bool local_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const;
  // Every particle may: a rock's check answer is noisy at any distance.
  bool may_explain(const State&, int, uint64_t) const { return true; }
  int rollout_actions(const State& s, int* out) const;  // the legal actions
  uint64_t legal_actions(const State& s) const;
  static int action_group(int) { return -1; }  // no relevance estimation (IRE)

 private:
  uint64_t check(const State& s, int rock, Rng& rng) const;

  int size_;
  double half_distance_;
  std::vector<std::pair<int, int>> rocks_;
  std::pair<int, int> start_;
};

}  // namespace agr
