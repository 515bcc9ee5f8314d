// A planner beyond RAGE: RAGE's search from root states drawn from the exact belief,
// with an optional sequential-halving root rule.
//
// Why: RAGE's particle belief is refilled by local moves after each step; a move
// weighs a changed fact only against the particle's own recorded answers, so one
// contradicting INSPECT_TYPE answer could flip the type, and a wrong-type delivery
// followed. Drawing each decision's root states from the exact posterior
// (ExactBelief) removes that error source; the search itself stays the native POMCP /
// RAGE code (no Python in the hot loop). Where the model is too large for the exact
// belief, the planner keeps RAGE's particles and says so (`exact() == false`).
//
// Also here: whole episodes of this planner against the model, with the counts the
// decision-quality targets are about (redundant and wrong-type deliveries, and
// wrong-type deliveries made while the belief gave the true type ≥ 0.9).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/episodes.hpp"
#include "agr/exact_belief.hpp"
#include "agr/pomcp.hpp"

namespace agr {

class BeliefPlanner {
 public:
  // exact: use the exact belief where the model allows it (else RAGE's particles).
  BeliefPlanner(const AgrModel& model, SearchParams params, uint64_t seed, bool exact = true)
      : m_(model), search_(model, params, seed), rng_(seed ^ 0xB5AD4ECEDA1CE2A9ull) {
    if (exact && ExactBelief::supported(model)) belief_ = std::make_unique<ExactBelief>(model);
  }

  bool exact() const { return belief_ != nullptr; }
  const ExactBelief* belief() const { return belief_.get(); }
  const Pomcp<AgrModel>& search() const { return search_; }

  void reset(long particles) {
    search_.reset(particles);
    particles_ = particles;
    if (belief_) belief_->reset();
  }

  int plan(long simulations, double time_limit, Diagnostics* diag) {
    if (belief_) {
      // As many root states as simulations (the particle count without a count),
      // at most 2^18: they are draws with replacement from the exact posterior.
      const long count = std::min(simulations > 0 ? simulations : particles_, kMaxRoots);
      belief_->sample(static_cast<size_t>(std::max(1L, count)), rng_, roots_);
      search_.set_particles(roots_);
    }
    return search_.plan(simulations, time_limit, diag);
  }

  // End a plan in progress (another thread) after its current simulation.
  void stop() { search_.stop(); }

  bool update(int action, uint64_t observation) {
    if (!belief_) return search_.update(action, observation);
    belief_->update(action, observation);
    return true;
  }

  // P(type) of the planner's belief: exact, or the particles' fractions.
  std::vector<double> p_type() const {
    if (belief_) return belief_->p_type();
    std::vector<double> out(static_cast<size_t>(m_.num_types()), 0.0);
    const auto& ps = search_.particles();
    for (const auto& s : ps) out[s.type] += 1.0 / static_cast<double>(ps.size());
    return out;
  }

 private:
  const AgrModel& m_;
  Pomcp<AgrModel> search_;
  Rng rng_;
  std::unique_ptr<ExactBelief> belief_;
  std::vector<AgrState> roots_;
  long particles_ = 1;
  static constexpr long kMaxRoots = 1L << 18;
};

struct QualityEpisode {
  EpisodeResult episode;
  int deliveries = 0;
  int redundant = 0;          // the part was on the hotel or in the inventory
  int wrong_type = 0;         // the worker's true type does not use the part
  int wrong_when_sure = 0;    // ... while the belief gave the true type >= 0.9
  double min_true_type = 1.0; // the lowest P(true type) at a delivery
};

// One episode of the belief planner (exact = false: RAGE's own particle belief) on the
// model; the environment starts from `type` / `available` when they are >= 0 (a
// scenario's hotel type and inventory), else from the model's initial distribution.
inline QualityEpisode run_quality_episode(const AgrModel& model, const SearchParams& params, bool exact,
                                          long simulations, uint64_t seed, int max_steps, int type,
                                          long long available) {
  const auto start = std::chrono::steady_clock::now();
  Rng env_rng(environment_seed(seed));
  AgrState world;
  model.sample_initial(world, env_rng);
  if (type >= 0) world.type = static_cast<uint8_t>(type);
  if (available >= 0) world.available = static_cast<uint32_t>(available) & model.part_mask();
  BeliefPlanner planner(model, params, agent_seed(seed), exact);
  planner.reset(simulations);
  QualityEpisode out;
  double discount = 1.0;
  Diagnostics diag;
  for (int t = 0; t < max_steps; ++t) {
    const int action = planner.plan(simulations, 0.0, &diag);
    out.episode.simulations += diag.simulations;
    const int part = AgrModel::bring_part(action);
    if (part >= 0) {
      const uint32_t b = 1u << part;
      const double sure = planner.p_type()[world.type];
      ++out.deliveries;
      if ((world.assembled | world.available) & b) ++out.redundant;
      if (!(model.type_mask(world.type) & b)) {
        ++out.wrong_type;
        if (sure >= 0.9) ++out.wrong_when_sure;
      }
      out.min_true_type = std::min(out.min_true_type, sure);
    }
    const StepResult r = model.step(world, action, env_rng);
    out.episode.discounted_return += discount * r.reward;
    out.episode.undiscounted_return += r.reward;
    discount *= model.discount(action);
    ++out.episode.steps;
    if (r.terminal) {
      out.episode.terminated = true;
      break;
    }
    if (!planner.update(action, r.observation)) out.episode.ran_out_of_particles = true;
  }
  out.episode.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace agr
