// A planner beyond RAGE: RAGE's search from root states drawn from the exact belief,
// with an optional sequential-halving root rule.
//
// Why: RAGE's particle belief is refilled by local moves after each step; a move
// weighs a changed fact only against the particle's own recorded answers, so one
// contradicting INSPECT_TYPE answer could flip the type, and a wrong-type delivery
// followed. Drawing each decision's root states from the exact posterior
// (ExactBelief) removes that error source; the search itself stays the native POMCP /
// RAGE code (no Python in the hot loop). The exact belief holds every world of up to
// 16 parts and 8 types; with more parts (the validation allows 32), or with
// exact = false, the planner keeps RAGE's particles and says so (`exact() == false`).
//
// Also here: whole episodes of this planner against the model, with the counts the
// decision-quality targets are about (redundant and wrong-type deliveries, and
// wrong-type deliveries made while the belief gave the true type ≥ 0.9).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/episodes.hpp"
#include "agr/exact_belief.hpp"
#include "agr/pomcp.hpp"

namespace agr {

class BeliefPlanner {
 public:
  // exact: use the exact belief where the model allows it (else RAGE's particles).
  // posterior_type (exact belief only): the root states' running type estimate is the
  // exact posterior over the type (AgrModel::set_type_posterior), so the rewards call a
  // type-specific delivery informed once the belief, not only the INSPECT_TYPE answers,
  // is sure of the type; false: the published estimate from the answers alone.
  // max_states: the exact belief's cap (see update: past it, particles).
  BeliefPlanner(const AgrModel& model, SearchParams params, uint64_t seed, bool exact = true,
                bool posterior_type = false, size_t max_states = kRealTimeStates)
      : m_(model), search_(model, params, seed), rng_(seed ^ 0xB5AD4ECEDA1CE2A9ull),
        posterior_type_(posterior_type), max_states_(max_states) {
    if (exact && ExactBelief::supported(model)) belief_ = std::make_unique<ExactBelief>(model, max_states_);
  }

  // The root's delivery rules (exact belief, timed model only; 0: off). With doubt ρ:
  // (1) a delivery whose part the posterior gives more than ρ of being on the hotel or
  // the table already is not taken at the root: a look (2 s) settles it before a trip
  // (~49 s) is wasted on it; (2) when some delivery is useful with probability ≥ 1 − ρ
  // (its part neither mounted nor at hand, and used by the type), the root brings one
  // of those (the search picks which) and does not look: no reading can change what
  // such a delivery is worth, and the search's value of a look is biased upward (the
  // best of many young observation nodes), so it kept looking while the worker waited.
  // (3) a delivery that only rule (1)'s doubt keeps from being sure (P(useful) +
  // P(already there) ≥ 1 − ρ) stays open to the search, and when the search picks it,
  // the robot takes the look that settles it instead: PERCEIVE where most of the doubt
  // is "mounted", INSPECT_INVENTORY where it is "at hand". Why: with such a delivery
  // simply removed from the root, the search (which knows rule (1) only at the root)
  // saw every look followed by that delivery inside its tree, so the looks differed
  // only in cost and noise; it chose INSPECT_TYPE, which cannot change the doubt, and
  // the next root held the delivery back again. Traced: archetypal-sensor-0.8,
  // seed 4 — P(yellow mounted) = 0.02 after one misread inventory answer, 400 steps of
  // looks (mostly INSPECT_TYPE) while the worker waited for yellow.
  // Why the timed model only: untimed, a look costs a step like a delivery, and at
  // α = 0.5 no reading ever settles rule (1).
  void set_doubt(double rho) { doubt_ = rho; }
  double doubt() const { return doubt_; }

  // Search on `requested` threads from now on (0: every core), as Pomcp::set_threads.
  void set_threads(int requested) { search_.set_threads(requested); }

  bool exact() const { return belief_ != nullptr; }
  const ExactBelief* belief() const { return belief_.get(); }
  const Pomcp<AgrModel>& search() const { return search_; }

  void reset(long particles) {
    search_.reset(particles);
    particles_ = particles;
    if (belief_) belief_->reset();
    if (fell_back_) belief_ = std::make_unique<ExactBelief>(m_, max_states_);  // a new episode
    fell_back_ = false;
  }

  int plan(long simulations, double time_limit, Diagnostics* diag) {
    if (belief_) {
      // As many root states as simulations (the particle count without a count),
      // at most 2^18: they are draws with replacement from the exact posterior.
      const long count = std::min(simulations > 0 ? simulations : particles_, kMaxRoots);
      if (posterior_type_) belief_->type_estimate_from_posterior();
      belief_->sample(static_cast<size_t>(std::max(1L, count)), rng_, roots_);
      if (doubt_ > 0.0 && m_.description().rules.timed_steps) {
        const RootRules rules = root_rules();
        search_.set_particles(roots_, rules.allowed | rules.held);
        const int action = search_.plan(simulations, time_limit, diag);
        const int part = AgrModel::bring_part(action);
        if (part < 0 || !((rules.held >> action) & 1u)) return action;
        const int look = rules.settle[static_cast<size_t>(part)];
        if (diag) diag->action = look;
        return look;
      }
      search_.set_particles(roots_);
    }
    return search_.plan(simulations, time_limit, diag);
  }

  // End a plan in progress (another thread) after its current simulation.
  void stop() { search_.stop(); }

  bool update(int action, uint64_t observation) {
    if (!belief_) return search_.update(action, observation);
    const double pruned = belief_->stats().pruned_mass;
    belief_->update(action, observation);
    if (belief_->stats().pruned_mass - pruned > kMaxPrunedMass) fall_back();
    return true;
  }

  // A look that observed nothing (ExactBelief::elapse). False where the planner holds
  // particles (their filter needs an observation): the belief then stays as it was.
  bool elapse(int action) {
    if (!belief_) return false;
    const double pruned = belief_->stats().pruned_mass;
    belief_->elapse(action);
    if (belief_->stats().pruned_mass - pruned > kMaxPrunedMass) fall_back();
    return true;
  }

  // The exact belief was given up for particles (see update).
  bool fell_back() const { return fell_back_; }

  // What the delivery rules (see set_doubt) make of the root, from the exact posterior:
  // the actions left, the deliveries held back by rule (3), and the look that settles each.
  struct RootRules {
    uint64_t allowed = 0;
    uint64_t held = 0;
    std::array<int, kMaxParts> settle{};
  };
  RootRules root_rules() const {
    if (!belief_) throw std::logic_error("root rules: the exact belief only");
    const int n = m_.num_parts();
    const auto parts = static_cast<size_t>(n);
    std::vector<double> mounted(parts, 0.0), at_hand(parts, 0.0), useful(parts, 0.0);
    for (size_t i = 0; i < belief_->size(); ++i) {
      const HiddenWorld h = belief_->world(i);
      const double p = belief_->probability(i);
      // The lazy belief's inventory bits are probabilities (HiddenWorld::p_at_hand).
      for (int part = 0; part < n; ++part) {
        const uint32_t b = 1u << part;
        const auto j = static_cast<size_t>(part);
        const double hand = (h.assembled & b) ? 0.0 : h.p_at_hand(part);
        if (h.assembled & b) mounted[j] += p;
        at_hand[j] += p * hand;
        if ((m_.type_mask(h.type) & b) && !(h.assembled & b)) useful[j] += p * (1.0 - hand);
      }
    }
    const uint64_t legal = m_.legal_actions(belief_->estimates());  // the deliveries: every root alike
    RootRules out;
    uint64_t sure = 0, allowed = 0;
    for (int part = 0; part < n; ++part) {
      const auto j = static_cast<size_t>(part);
      const uint64_t a = uint64_t{1} << (kFirstBring + part);
      const double redundant = mounted[j] + at_hand[j];
      if (useful[j] >= 1.0 - doubt_) sure |= a;
      if (redundant <= doubt_) {
        allowed |= a;
      } else if ((legal & a) && useful[j] + redundant >= 1.0 - doubt_) {  // rule (3)
        out.held |= a;
        out.settle[j] = mounted[j] >= at_hand[j] ? kPerceive : kInspectInventory;
      }
    }
    if (sure & legal) {
      out.allowed = sure & legal;
      out.held = 0;
      return out;
    }
    const uint64_t looks = (uint64_t{1} << kPerceive) | (uint64_t{1} << kInspectType) | (uint64_t{1} << kInspectInventory);
    out.allowed = looks | allowed;
    return out;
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
  bool posterior_type_ = false;
  double doubt_ = 0.0;
  // The posterior no longer fits the real-time cap: from here on RAGE's particles,
  // drawn from what the capped belief still holds. Why: on a 16-part world the exact
  // update at 2^20 states took 40–60 s, and its posterior is wide from the first looks
  // (244 676 worlds after three looks and an inventory look).
  void fall_back() {
    if (posterior_type_) belief_->type_estimate_from_posterior();
    belief_->sample(static_cast<size_t>(std::max(1L, std::min(particles_, kMaxRoots))), rng_, roots_);
    search_.set_particles(roots_);
    belief_.reset();
    fell_back_ = true;
  }

  static constexpr long kMaxRoots = 1L << 18;
  // The exact belief's cap while it plans in real time (the workshop peaks at 8 000–
  // 59 000 worlds), and the mass one update may drop before the planner takes particles.
  static constexpr size_t kRealTimeStates = size_t{1} << 17;
  static constexpr double kMaxPrunedMass = 1e-4;
  size_t max_states_ = kRealTimeStates;
  bool fell_back_ = false;
};

struct QualityEpisode {
  EpisodeResult episode;
  int deliveries = 0;
  int redundant = 0;          // the part was on the hotel or in the inventory
  int wrong_type = 0;         // the worker's true type does not use the part
  int wrong_when_sure = 0;    // ... while the belief gave the true type >= 0.9
  double min_true_type = 1.0; // the lowest P(true type) at a delivery
  // The native stand-in for the real run's worker waiting (agr.app.summary: from each
  // "waiting_started" to its "waiting_ended"): the real worker that finds its part missing
  // waits one pace for it, then decides afresh, so this is the worker's failed decisions
  // times the pace (one step each when untimed). A wait the delivery ends early counts
  // whole, for every robot alike.
  double waiting_seconds = 0.0;
  // The first version's measure, kept for comparison: model seconds with a part the worker
  // once found missing not yet delivered (half of a step in which that began or ended). It
  // also counts a mistaken need of a part the true type does not use, until the episode ends.
  double needed_seconds = 0.0;
  int failed_decisions = 0;
  double seconds_to_complete = -1.0;  // model seconds until the hotel was complete (-1: never)
};

// How long one robot action lasts in the model (Timing), 1 when the model is untimed.
inline double action_seconds(const AgrModel& model, int action) {
  const Timing& t = model.description().timing;
  if (!model.description().rules.timed_steps || t.pace <= 0.0) return 1.0;
  if (action == kPerceive) return t.perceive;
  if (action == kInspectType) return t.inspect_type;
  if (action == kInspectInventory) return t.inspect_inventory;
  return t.bring;
}

// Seconds between two worker decisions: the pace, or one step when untimed.
inline double decision_seconds(const AgrModel& model) {
  const Timing& t = model.description().timing;
  return model.description().rules.timed_steps && t.pace > 0.0 ? t.pace : 1.0;
}

// The omniscient robot of the native episodes (the reference of the waiting figures):
// it sees the true world and brings the true type's parts that are neither mounted
// nor on the table (and still in storage), those the worker waits for first, in part
// order; otherwise it watches. No belief and no search.
inline int omniscient_action(const AgrModel& model, const AgrState& world) {
  const uint32_t missing = model.type_mask(world.type) & ~world.assembled & ~world.available &
                           world.stocked & model.part_mask();
  if (world.complete || missing == 0) return kPerceive;
  const uint32_t pool = (world.needed & missing) ? (world.needed & missing) : missing;
  return kFirstBring + __builtin_ctz(pool);
}

// One episode of the belief planner (exact = false: RAGE's own particle belief) on the
// model; the environment starts from `type` / `available` when they are >= 0 (a
// scenario's hotel type and inventory), else from the model's initial distribution.
// omniscient: the omniscient robot acts instead of the planner (no search).
//
// environment: the model the world follows, when it differs from the planner's (a scenario
// without faults loses no box, while the planner's model still allows for it); null: `model`.
inline QualityEpisode run_quality_episode(const AgrModel& model, const SearchParams& params, bool exact,
                                          long simulations, uint64_t seed, int max_steps, int type,
                                          long long available, bool omniscient = false,
                                          bool posterior_type = false,
                                          const AgrModel* environment = nullptr, double doubt = 0.0) {
  const auto start = std::chrono::steady_clock::now();
  const AgrModel& env = environment ? *environment : model;
  if (env.num_parts() != model.num_parts() || env.num_types() != model.num_types())
    throw std::invalid_argument("environment: must have the planner model's parts and types");
  Rng env_rng(environment_seed(seed));
  AgrState world;
  env.sample_initial(world, env_rng);
  if (type >= 0) world.type = static_cast<uint8_t>(type);
  if (available >= 0) world.available = static_cast<uint32_t>(available) & model.part_mask();
  BeliefPlanner planner(model, params, agent_seed(seed), exact, posterior_type);
  planner.set_doubt(doubt);
  planner.reset(simulations);
  QualityEpisode out;
  double discount = 1.0;
  Diagnostics diag;
  double clock = 0.0;
  for (int t = 0; t < max_steps; ++t) {
    const int action = omniscient ? omniscient_action(model, world) : planner.plan(simulations, 0.0, &diag);
    if (!omniscient) out.episode.simulations += diag.simulations;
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
    const bool waiting_before = world.needed != 0;
    const uint8_t failed_before = world.failed_decisions;
    const StepResult r = env.step(world, action, env_rng);
    const double seconds = action_seconds(model, action);
    const int failed = static_cast<uint8_t>(world.failed_decisions - failed_before);
    out.failed_decisions += failed;
    out.waiting_seconds += failed * decision_seconds(model);
    out.needed_seconds += seconds * 0.5 * ((waiting_before ? 1 : 0) + (world.needed != 0 ? 1 : 0));
    clock += seconds;
    if (world.complete && out.seconds_to_complete < 0.0) out.seconds_to_complete = clock;
    out.episode.discounted_return += discount * r.reward;
    out.episode.undiscounted_return += r.reward;
    discount *= model.discount(action);
    ++out.episode.steps;
    if (r.terminal) {
      out.episode.terminated = true;
      break;
    }
    if (!omniscient && !planner.update(action, r.observation)) out.episode.ran_out_of_particles = true;
  }
  out.episode.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace agr
