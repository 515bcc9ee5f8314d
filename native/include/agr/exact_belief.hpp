// An exact Bayesian belief over the hidden world of the AGR model.
//
// Why: a particle belief refilled by local moves weighs each new fact only against
// the particle's own recorded answers, so one contradicting INSPECT_TYPE answer could
// move P(type) to ≈ α against a mounted part that only the true type uses. Here the
// belief is the posterior itself: a sparse distribution over the hidden facts
// (type, assembled set, inventory set, needed set, the worker's activity), pushed
// through the model's own transition (every branch of the worker chain enumerated
// with its probability) and weighed with the model's observation likelihood. The
// robot's running estimates are a function of the action–observation history alone,
// so they are the same in every hidden state and are kept once, in a template state.
//
// When: the joint space type × 2^N × 2^N must fit 2^20 states (the workshop is
// 2 × 2^8 × 2^8 = 131 072); `supported()` says so, and the planners fall back to
// particles otherwise. The support is capped at `max_states` (the smallest
// probabilities are dropped and their mass reported), so memory stays below
// ~64 MB at the cap. An observation that no state explains (a sensor error outside
// the model, e.g. two wrong bits) does not empty the belief: every bit vector then
// counts as possible with one factor (1 − α)/N per wrong bit, and the event is counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/rng.hpp"

namespace agr {

// The facts of a state that the robot does not see directly.
struct HiddenWorld {
  uint32_t assembled = 0;
  uint32_t available = 0;
  uint32_t needed = 0;
  uint8_t type = 0;
  Activity activity = Activity::None;
  uint8_t object = kNoPart;
  WorkerResult result = WorkerResult::Ok;
  bool complete = false;
};

struct ExactBeliefStats {
  size_t states = 0;            // hidden states with positive probability now
  size_t peak_states = 0;       // the most held after any update
  double pruned_mass = 0.0;     // probability dropped by the cap and the floor, in total
  int unexplained = 0;          // observations no state explained (robust weighting used)
  int updates = 0;
};

class ExactBelief {
 public:
  static constexpr size_t kMaxJointStates = size_t{1} << 20;

  // Whether this model's joint space type × 2^N × 2^N fits kMaxJointStates.
  static bool supported(const AgrModel& model);

  explicit ExactBelief(const AgrModel& model, size_t max_states = kMaxJointStates,
                       double floor = 1e-13);

  // The initial belief (spec §2): type uniform, each part in the inventory a fair coin.
  void reset();
  // Bayes' rule after the real action and its observation, given that the step was not
  // terminal. Returns false when no state explained the observation.
  bool update(int action, uint64_t observation);

  // Make the common running type estimate read this posterior (AgrModel::set_type_posterior):
  // for a planner whose rewards should judge "informed" by everything observed.
  void type_estimate_from_posterior() { m_.set_type_posterior(base_, p_type()); }

  // One root state: hidden facts drawn from the posterior, the common estimates.
  AgrState sample(Rng& rng) const;
  void sample(size_t count, Rng& rng, std::vector<AgrState>& out) const;

  // Marginals of the posterior.
  std::vector<double> p_type() const;
  std::vector<double> p_assembled() const;
  std::vector<double> p_empty() const;
  std::vector<double> p_needed() const;
  double p_complete() const;

  // The support, for tests and diagnostics: hidden facts and their probabilities.
  size_t size() const { return keys_.size(); }
  HiddenWorld world(size_t i) const { return unpack(keys_[i]); }
  double probability(size_t i) const { return probs_[i]; }
  const AgrState& estimates() const { return base_; }
  const ExactBeliefStats& stats() const { return stats_; }
  size_t bytes() const { return keys_.capacity() * sizeof(uint64_t) + probs_.capacity() * 2 * sizeof(double); }

  // The hidden facts' distribution after one step of `action` from `world`, with the
  // observation's likelihood applied (observation ignored when `weigh` is false): the
  // model's transition, enumerated. Exposed so a test can compare it with sampled steps.
  // A complete world yields nothing (its step is terminal).
  void transition(const HiddenWorld& world, int action, uint64_t observation, bool weigh,
                  std::vector<std::pair<HiddenWorld, double>>& out) const;

 private:
  uint64_t pack(const HiddenWorld& h) const;
  HiddenWorld unpack(uint64_t key) const;
  AgrState compose(const HiddenWorld& h) const;
  using Distribution = std::unordered_map<uint64_t, double>;
  // One step of every world of `in` (unnormalised; observation weighed if `weigh`).
  Distribution propagate(const Distribution& in, int action, uint64_t observation, bool weigh) const;
  template <class Emit>
  void worker_decision(const HiddenWorld& h, double p, Emit& emit) const;
  template <class Emit>
  void worker_step(const HiddenWorld& h, double p, Emit& emit) const;
  template <class Emit>
  void draw(const HiddenWorld& h, double p, Emit& emit, bool timed) const;
  double likelihood(const HiddenWorld& h, int action, uint64_t observation, bool robust) const;
  void rebuild_cumulative();

  const AgrModel& m_;
  size_t max_states_;
  double floor_;
  bool timed_;
  int decisions_whole_[4] = {0, 0, 0, 0};
  double decisions_frac_[4] = {0, 0, 0, 0};
  AgrState base_;               // the common running estimates and storage
  std::vector<uint64_t> keys_;  // packed hidden worlds
  std::vector<double> probs_;   // their probabilities (sum 1)
  std::vector<double> cumulative_;
  mutable bool robust_ = false;  // during an update: weigh with the robust likelihood
  ExactBeliefStats stats_;
};

}  // namespace agr
