// The AGR-POMDP of the insect-hotel assistant (shared/spec/agr-pomdp.md), profile ecmr2025.
//
// A state holds the true world (worker, hotel type, parts) and the robot's running
// information estimates. The estimates are kept as exact evidence counts instead of
// floating-point likelihood products: every update multiplies a likelihood by α or
// 1 − α, so a likelihood is α^i (1 − α)^j and only the counts need storing. This keeps
// a particle at ~250 bytes (a memcpy to copy) and makes each "reliable?" test an
// integer or a couple of multiply-adds. Reliability is cached in bit masks whenever
// evidence changes, so rewards and shaping read bits only.
//
// The quirks of the published model are kept as named rules (see kRule... below and
// the spec's "quirk" notes); nothing depends on NaN arithmetic.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "agr/domain.hpp"
#include "agr/rng.hpp"

namespace agr {

constexpr int kMaxParts = 32;
constexpr int kMaxTypes = 8;
constexpr uint8_t kNoPart = 0xFF;

enum Action : int { kPerceive = 0, kInspectType = 1, kInspectInventory = 2, kFirstBring = 3 };
// The observations of a delivery (BRING p). kBringLost: the box left storage and cannot
// be found or reached again (a dropped box the robot could not pick up), so the part is
// unavailable from then on (assist profile, with hotel.model.bring_lost > 0).
enum BringObservation : uint64_t { kBringFailed = 0, kBringDelivered = 1, kBringLost = 2 };
enum class Activity : uint8_t { None, Wait, Assemble, Remove };
enum class WorkerResult : uint8_t { Ok, Fail, Done };

// What an idle worker decides to do next (spec §5): the one decision function of the
// worker's chain, shared by the published chain, the timed chain and (cross-checked
// step by step in tests/worlds) the simulated worker of worlds/worker.py.
enum class WorkerMove : uint8_t { Complete, Remove, Pause, Idle, Fetch };
struct WorkerChoice {
  WorkerMove move = WorkerMove::Pause;
  int part = -1;  // Remove, Fetch: the part
};

// The index of the k-th set bit of m (k < popcount(m)), counting from bit 0.
inline int nth_bit(uint32_t m, uint32_t k) {
  // A binary search on popcounts: no loop whose length depends on k (a random draw,
  // so the branches of a loop would be mispredicted).
  int pos = 0;
  for (int width = 16; width > 0; width /= 2) {
    const uint32_t low = m & ((1u << width) - 1u);
    const auto count = static_cast<uint32_t>(__builtin_popcount(low));
    const bool up = k >= count;
    k = up ? k - count : k;
    m = up ? m >> width : low;
    pos += up ? width : 0;
  }
  return pos;
}

struct Rewards {
  double perceive = -0.5;
  double inspect_type = -0.5;
  double inspect_type_ambiguous = -1.0;
  double inspect_inventory = -0.5;
  double bring_failed = -2.0;
  double bring_uninformed = -10.0;
  double bring_needed = 2.0;
  double bring_anticipated = -2.0;
  // Beyond the published model (0 there): added to a delivery of a part the worker's
  // true type does not use, so that bringing the wrong type's part costs in every
  // particle where it is wrong, not only when the estimates say so.
  double bring_unused = 0.0;
  double assemble_ok = 2.0;
  double assemble_failed = -2.0;
  double complete = 5.0;
};

struct Shaping {
  double weight = 10.0;  // α_PGS
  double goal = 1.0;
  double not_goal = -1.0;
  double uncertain = -0.5;
  double done_bonus = 1.5;
  double needed_bonus = 1.0;
};

// Behaviour profiles. ecmr2025 is the published model with its quirks; assist goes
// beyond it where the published rules mislead the planner: RAGE's Δ is the exact
// potential difference, a reinvigorated particle must explain the last observation
// whatever it changed, and the model may be timed (Timing). A profile is nothing but a
// preset of Rules (rules_for); the model reads the rules, never the profile.
enum class Profile : uint8_t { Ecmr2025, Assist };

// The model's named rule switches. Each published quirk (spec "quirk" notes) and each
// change of the assist profile is one switch, so that a world file can turn a single
// rule on or off (hotel.model.rules) on top of its profile's preset.
struct Rules {
  // --- Quirks of the published model; on in both presets. ---
  // §4: a probability of exactly 0 or 1 fails the entropy test (so a delivery's
  // P(empty) = 0 is "not enough information" until the next inventory inspection).
  bool certain_unreliable = true;
  // §4: PERCEIVE likelihoods are clamped at assembled_floor after every update, which
  // makes old evidence drift back towards 0.5.
  bool clamp_assembled = true;
  // §5: a delivery sets P(empty) of its container to exactly 0 (off: the likelihoods
  // reset to 1, P(empty) = 0.5).
  bool delivery_zeroes_empty = true;
  // §5: the completion reward is paid on the completion step and again on the
  // terminal step (off: once).
  bool completion_paid_twice = true;
  // --- The published rules that the assist profile replaces. ---
  // §8: RAGE's Δ is the published incremental term, which ignores new `needed` flags
  // and the P(empty) reset of a delivery (off: the exact Φ(s') − Φ(s)).
  bool published_delta = true;
  // RAGE's rollout policy maximises the shaped reward r + α_PGS·Δ instead of Δ alone.
  bool reward_aware_rollouts = false;
  // Timed model, exact Δ: the rollout policy scores each candidate by the robot's own
  // effect (its reward and the Φ it changes at the end of its duration), leaving out
  // the worker's moves during it, which a long delivery would count and a short look not.
  bool own_effect_rollouts = false;
  // Timed model: a rollout that reaches a dead end (a part the true type uses is neither
  // mounted, at hand nor in storage, so the hotel can never be finished) ends with the
  // return of looking on to the depth limit, with only the worker simulated (what
  // AgrModel::dead_end_return computes), instead of running the rollout policy there.
  bool dead_end_rollouts = false;
  // Timed model, RAGE's reward-aware, own-effect rollouts with the exact Δ: a rollout
  // stalled where that policy can never deliver what the true type still lacks ends with
  // the same look-on tail, plus the Φ its inventory looks still earn (AgrModel::stalled,
  // stalled_return). Stalled: every part the true type lacks is a type-specific part
  // whose delivery the type test calls a guess, with its container's estimate reliable,
  // and the type estimate can no longer change (assumed, which is sticky, or nothing on
  // the hotel or the table that could tell it). Such a delivery then scores
  // bring_uninformed + α·(½ of a needed part) ≤ −5 against a look's −0.1, so the policy
  // only looks, to the depth limit: from the workshop's prior 26–41 % of RAGE's rollout
  // steps (README, "Speed of the deployed model", session 8).
  bool stalled_rollouts = false;
  // PERCEIVE evidence of a part is a net count (readings "mounted" − "not mounted")
  // held within ±(n* + 1), n* the readings one estimate needs to pass the entropy test:
  // the estimate follows a part that gets mounted (or taken off) within a few looks, and
  // stray readings no longer pile up. Why: with growing counts and clamp_assembled, two
  // stray "mounted" readings among a score of "not mounted" ones, or any mounting after
  // three looks, leave both likelihoods at the floor: P = 0.5, unreliable for good. A
  // long episode's missing part then could never be brought "informed"; in a RAGE
  // search from the workshop's prior, rollouts stalled that way to the depth limit
  // (with the rule: 7.9 % → 4.1 % of rollouts, 60 % → 32 % of rollout steps).
  // README, "Decision quality", change 9.
  bool recent_assembled_evidence = false;
  // Reinvigoration moves weigh a changed fact by the particle's own evidence counts
  // (Metropolis–Hastings) instead of proposing any fact uniformly (spec §7 moves).
  bool evidence_moves = false;
  // A reinvigorated particle must explain the last observation whatever the move
  // changed (the published moves check only their own fact).
  bool explain_last_observation = false;
  // A world may time the model (Timing): one step is one robot action of its duration.
  bool timed_steps = false;
  // A world may give storage one box per part (HotelDescription::storage_parts).
  bool finite_storage = false;
  // --- Beyond both presets: any number of hotel types (the K = 2 preset keeps it off). ---
  // INSPECT_TYPE is informative whenever the assembled parts rule out some type but not
  // all (1 ≤ |consistent types| < K; for two types the published test, "exactly one
  // type owns an assembled type-specific part", is the same), and a delivery of a
  // type-specific part is informed when every still-likely type (running estimate
  // ≥ 1 − p*, p* the entropy test's bound: 0.110 at ε = 0.5) uses it, instead of "the
  // type is assumed (sticky) and the believed type uses it". A type with no part of
  // its own can then be recognised, and a part every remaining candidate shares may be
  // brought before the type is known.
  bool consistent_types = false;
  // --- Beyond both presets: a planner's own objective (bayes-rage turns it on). ---
  // A delivery of a part only some types use is judged by the sampled world's type, not
  // by the type test of the running estimates: in the worlds whose type uses the part it
  // earns what an informed delivery earns, in the others bring_uninformed and
  // bring_unused as before. With a belief that weighs the worlds exactly, a guess is
  // then worth its probability of being right, instead of −10 even when right.
  bool type_guesses_by_world = false;
  // Guided rollouts (SearchParams::guided_rollouts) do not read the sampled world's
  // type: a part only some types use, which the worker waits for, is brought once the
  // running estimates tell the type (or, where nothing could tell it, guessed by them);
  // until then the rollout watches, as the robot must (bayes-rage turns it on).
  bool blind_guided_rollouts = false;
};

// Every rule with its name and a one-line description, for bindings and error messages.
struct RuleInfo {
  const char* name;
  bool Rules::*field;
  const char* description;
};
inline constexpr RuleInfo kRuleTable[] = {
    {"certain_unreliable", &Rules::certain_unreliable,
     "a probability of exactly 0 or 1 fails the entropy test (published quirk)"},
    {"clamp_assembled", &Rules::clamp_assembled,
     "PERCEIVE likelihoods are clamped at assembled_floor after every update (published quirk)"},
    {"delivery_zeroes_empty", &Rules::delivery_zeroes_empty,
     "a delivery sets P(empty) of its container to exactly 0 (published quirk)"},
    {"completion_paid_twice", &Rules::completion_paid_twice,
     "the completion reward is paid on the completion and the terminal step (published quirk)"},
    {"published_delta", &Rules::published_delta,
     "RAGE's delta ignores new needed flags and the P(empty) reset (published; off: exact potential difference)"},
    {"reward_aware_rollouts", &Rules::reward_aware_rollouts,
     "RAGE's rollouts maximise r + weight * delta instead of delta alone (assist)"},
    {"own_effect_rollouts", &Rules::own_effect_rollouts,
     "RAGE's rollout trials score the robot's own effect, not the worker's moves during the action (assist)"},
    {"dead_end_rollouts", &Rules::dead_end_rollouts,
     "a rollout at a dead end (a part of the true type nowhere) ends with the return of looking on (assist)"},
    {"stalled_rollouts", &Rules::stalled_rollouts,
     "a RAGE rollout that can only look on (what the type lacks is a guess it never makes) ends with that tail (assist)"},
    {"recent_assembled_evidence", &Rules::recent_assembled_evidence,
     "PERCEIVE evidence of a part is a net count held within the readings one estimate needs, plus one (assist)"},
    {"evidence_moves", &Rules::evidence_moves,
     "reinvigoration moves weigh a changed fact by the particle's evidence (assist)"},
    {"explain_last_observation", &Rules::explain_last_observation,
     "a reinvigorated particle must explain the last observation (assist)"},
    {"timed_steps", &Rules::timed_steps, "the world may time the model with 'timing' (assist)"},
    {"finite_storage", &Rules::finite_storage,
     "storage holds one box per part and a delivery takes it (assist)"},
    {"consistent_types", &Rules::consistent_types,
     "INSPECT_TYPE and informed deliveries for any number of types (off in both presets)"},
    {"type_guesses_by_world", &Rules::type_guesses_by_world,
     "a type-specific delivery is judged by the sampled world's type, not the type test (off in both presets)"},
    {"blind_guided_rollouts", &Rules::blind_guided_rollouts,
     "guided rollouts bring a type-specific part only once the estimates tell the type (off in both presets)"},
};

// The preset rules of a profile.
inline Rules rules_for(Profile profile) {
  Rules r;
  if (profile == Profile::Assist) {
    r.published_delta = false;
    r.reward_aware_rollouts = true;
    r.own_effect_rollouts = true;
    r.dead_end_rollouts = true;
    r.stalled_rollouts = true;
    r.recent_assembled_evidence = true;
    r.evidence_moves = true;
    r.explain_last_observation = true;
    r.timed_steps = true;
    r.finite_storage = true;
  }
  return r;
}

// Assist profile: how long each robot action takes and how often the worker makes a
// decision, so that one model step is one robot action of its real duration (a
// delivery lasts about ten perceptions). During an action of d seconds the worker makes
// d / pace decisions on average (the whole part, plus one more with the fractional part
// as probability); the chain's bookkeeping moves (back to idle after an assembly, a
// removal or a wait) take no time, as for the simulated worker. pace 0 keeps the
// published chain: one worker step per action.
struct Timing {
  double pace = 0.0;  // seconds between two decisions of the worker; 0: untimed
  double perceive = 0.0;
  double inspect_type = 0.0;
  double inspect_inventory = 0.0;
  double bring = 0.0;
};

// Everything that defines one hotel instance; built from a world file's hotel section.
struct HotelDescription {
  // The profile the rules were preset from (set both with set_profile).
  Profile profile = Profile::Ecmr2025;
  Rules rules;
  void set_profile(Profile p) {
    profile = p;
    rules = rules_for(p);
  }
  std::vector<std::string> part_names;
  std::vector<std::string> type_names;
  std::vector<std::vector<int>> types;  // part indices per type (order kept: the worker samples it)
  double accuracy = 0.85;
  double expertise = 0.9;
  double pause = 0.25;
  double bring_success = 1.0;
  // Assist profile: the probability that a delivery loses the box for good (observation
  // kBringLost, the part out of stock). 0: a delivery never loses it (the published model).
  double bring_lost = 0.0;
  double discount = 0.99;
  int horizon = 100;
  double entropy_threshold = 0.5;
  double assembled_floor = 0.001;
  Rewards rewards;
  Shaping shaping;
  Timing timing;
  // Assist profile: the parts that have a box in storage, one delivery each (a delivery
  // takes the box). Empty: storage never runs out (the published model).
  std::vector<int> storage_parts;
};

// One particle. Plain data, trivially copyable.
struct AgrState {
  uint32_t assembled = 0;   // part p is on the hotel
  uint32_t available = 0;   // part p is in the inventory
  uint32_t needed = 0;      // the worker found p missing (cleared by delivering p)
  uint32_t inv_reliable = 0;  // cached: reliable(P(container p empty))
  uint32_t asm_reliable = 0;  // cached: reliable(P(part p assembled))
  uint32_t inv_delivered = 0; // P(empty p) was set to exactly 0 by a delivery (spec §5)
  uint32_t inv_flipped = 0;   // P(empty p) was mirrored by a reinvigoration move (display only)
  uint32_t stocked = 0;       // parts with a box left in storage (all, when storage is unlimited)
  std::array<int16_t, kMaxParts> inv_evidence{};  // #"present" − #"absent" since the last reset
  std::array<uint16_t, kMaxParts> asm_present{};  // PERCEIVE said "assembled"
  std::array<uint16_t, kMaxParts> asm_absent{};   // PERCEIVE said "not assembled"
  std::array<uint16_t, kMaxTypes> type_hits{};    // INSPECT_TYPE answered this type
  uint16_t type_answers = 0;                      // informative INSPECT_TYPE answers
  uint8_t type = 0;
  Activity activity = Activity::None;
  uint8_t object = kNoPart;
  WorkerResult result = WorkerResult::Ok;
  bool complete = false;
  bool type_assumed = false;  // sticky: set once the type estimate passes the entropy test
  bool type_reliable = false; // cached: the type estimate passes the entropy test now
  uint8_t believed_type = 0;  // cached: the most probable type (ties to the later type)
  uint8_t likely_types = 0;   // cached: types whose estimate is >= 1 − p* (rule consistent_types)
  // Worker decisions that found their part missing, modulo 256 (h15's hook for the native
  // quality episodes: the real worker waits one pace after each, so episodes read the
  // change over a step as the worker's waiting; it fills a padding byte, no rule reads it).
  uint8_t failed_decisions = 0;
  // A log prior weight per type under the INSPECT_TYPE answers' likelihoods: 0 in every
  // state the model makes (the published estimate, uniform prior). A planner that
  // tracks the exact posterior sets it on its root states (set_type_posterior), so the
  // rewards' "informed" test reads everything observed, not only the answers.
  std::array<float, kMaxTypes> type_prior{};
};

// The quantities of a state that RAGE's Δ reads before a step (spec §8), so that
// shaping needs no copy of the state.
struct ShapingProbe {
  uint32_t needed = 0;
  bool type_reliable = false;
  int inv_unreliable = 0;
  double phi = 0.0;  // Φ(s), for the exact potential difference (rule published_delta off)
};

// What the potential Φ and RAGE's Δ read of a state after a step: a few bits, so a
// rollout trial can be scored without a copy of the whole state.
struct Outcome {
  uint32_t needed = 0;
  uint32_t inv_reliable = 0;
  bool complete = false;
  bool type_reliable = false;
  Activity activity = Activity::None;
  WorkerResult result = WorkerResult::Ok;
};

// What a delivery of each part earns in one state (spec §6, AgrModel::bring_reward),
// as bit masks: the rollout trials read every candidate delivery from one of these.
struct BringRewards {
  uint32_t needed = 0;       // informed and needed: bring_needed
  uint32_t anticipated = 0;  // informed, not needed yet: bring_anticipated
  uint32_t unused = 0;       // the true type does not use it: bring_unused on top
  double bring_needed = 0.0, bring_anticipated = 0.0, bring_uninformed = 0.0, bring_unused = 0.0;
  double of(int part) const {
    const uint32_t b = 1u << part;
    const double base = (needed & b) ? bring_needed : ((anticipated & b) ? bring_anticipated : bring_uninformed);
    return (unused & b) ? base + bring_unused : base;
  }
};

// One candidate of RAGE's rollout policy and the score of its one-step trial.
struct RolloutTrial {
  int action = 0;
  double score = 0.0;
};

// Delivery trials of the rollout policy that share one score: the deliveries of the
// parts in `parts` (the policy reads a trip's deliveries by groups, not one by one).
struct DeliveryGroup {  // no initialisers: a policy step fills only the groups it uses
  double score;
  uint32_t parts;
};

// What the rollout policy chooses from: the looks' trials one by one, in pgs_actions
// order, and the deliveries' trials by groups of equal score (a part in one group only).
struct PolicyTrials {
  std::array<RolloutTrial, kFirstBring> looks;  // filled up to num_looks
  int num_looks = 0;
  // One group for the deliveries that delivered nothing (a lost box or a failed trip),
  // and up to 24 for those that arrived (3 reward kinds × unused × needed × reliability).
  std::array<DeliveryGroup, 25> groups;  // filled up to num_groups
  int num_groups = 0;
};

// Per-part and per-type probabilities of one state's running estimates.
struct EstimateSummary {
  std::vector<double> p_type;
  std::vector<double> p_assembled;
  std::vector<double> p_empty;
  bool type_assumed = false;
};

class AgrModel {
 public:
  using State = AgrState;
  using Probe = ShapingProbe;
  static constexpr bool kHasShaping = true;

  explicit AgrModel(HotelDescription description);

  const HotelDescription& description() const { return d_; }
  int num_parts() const { return n_; }
  // One step is one robot action of its duration (HotelDescription::timing).
  bool timed() const { return timed_; }
  int num_types() const { return k_; }
  int num_actions() const { return n_ + 3; }
  // γ of one step: per action, or with timing γ per worker decision (pace), so that a
  // delivery is discounted as the ten perceptions that take as long.
  double discount(int action) const {
    return timed_ ? discount_[static_cast<size_t>(std::min(action, static_cast<int>(kFirstBring)))] : d_.discount;
  }
  uint32_t part_mask() const { return all_; }
  uint32_t type_mask(int t) const { return type_mask_[static_cast<size_t>(t)]; }
  uint32_t specific_mask() const { return specific_; }
  static int bring_part(int action) { return action >= kFirstBring ? action - kFirstBring : -1; }
  // Domain hook of the search's relevance estimation (IRE): the deliveries of one part
  // form an action group; the other actions belong to none (-1).
  static int action_group(int action) { return bring_part(action); }
  int num_groups() const { return n_; }
  uint32_t all_groups() const { return all_; }

  void sample_initial(State& s, Rng& rng) const;
  StepResult step(State& s, int action, Rng& rng) const;
  bool local_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const;
  // Whether `s`, stepped with `last_action` and moved by local_move, can still explain
  // `last_obs` (rule explain_last_observation; false: certainly not, see domain.hpp).
  // After an inventory look from the prior about 2 in 3 particles cannot, and each
  // transform takes ~400 attempts: skipping their steps makes RAGE's update ~2× faster.
  bool may_explain(const State& s, int last_action, uint64_t last_obs) const;
  // The most worker decisions a step with this action can hold.
  int max_worker_decisions(int action) const;
  // Every action is legal but a delivery from an empty storage place.
  uint64_t legal_actions(const State& s) const {
    return ((1ull << kFirstBring) - 1) | (static_cast<uint64_t>(s.stocked & all_) << kFirstBring);
  }
  int rollout_actions(const State& s, int* out) const {
    int count = 0;
    for (int a = 0; a < kFirstBring; ++a) out[count++] = a;
    for (uint32_t m = s.stocked & all_; m; m &= m - 1) out[count++] = kFirstBring + __builtin_ctz(m);
    return count;
  }

  // --- Observations (from the state before the worker moves) ---
  uint64_t observe_workspace(const State& s, Rng& rng) const;
  uint64_t observe_inventory(const State& s, Rng& rng) const;
  uint64_t observe_type(const State& s, Rng& rng) const;
  // Types whose part set contains every assembled part (bit t = type t).
  uint32_t consistent_types(uint32_t assembled) const;
  // Whether INSPECT_TYPE gives an informative answer with these parts assembled.
  bool type_informative(uint32_t assembled) const;
  // P(obs | s) of a perception action, exactly as observe_* generate it: the exact
  // belief weighs states with it.
  double observation_likelihood(const State& s, int action, uint64_t obs) const;
  // MSB-first encoding of a part mask (spec §4) and back.
  uint64_t encode(uint32_t mask) const;
  uint32_t decode(uint64_t obs) const;

  // --- Estimate updates (spec §4) ---
  void update_assembled(State& s, uint64_t obs) const;
  void update_inventory(State& s, uint64_t obs) const;
  void update_type(State& s, uint64_t obs) const;
  // A successful delivery of `part`: restock it and reset its container's estimate.
  void deliver(State& s, int part) const;

  // --- Rewards and shaping (spec §6, §8) ---
  double bring_reward(const State& s, int part) const;
  BringRewards bring_rewards(const State& s) const;
  // Parts whose delivery passes the type test: every type-specific part of the assumed
  // type (published rule), or of every still-likely type (consistent_types).
  uint32_t type_informed_parts(const State& s) const;
  static Outcome outcome(const State& s) {
    return {s.needed, s.inv_reliable, s.complete, s.type_reliable, s.activity, s.result};
  }
  double potential(const Outcome& o) const {
    return phi_[phi_index(o.complete, o.type_reliable, __builtin_popcount(o.needed & all_),
                          unreliable_containers(o.inv_reliable))];
  }
  double potential(const State& s) const { return potential(outcome(s)); }
  Probe probe(const State& s) const {
    const double phi = d_.rules.published_delta ? 0.0 : potential(s);
    return {s.needed, s.type_reliable, unreliable_containers(s), phi};
  }
  double shaping_delta(const Probe& before, const Outcome& after, int action) const;
  double shaping_delta(const Probe& before, const State& after, int action) const {
    return shaping_delta(before, outcome(after), action);
  }
  double shaping_weight() const { return d_.shaping.weight; }
  // What RAGE's rollout policy maximises over the one-step trials: Δ in the published
  // model; with rule reward_aware_rollouts the shaped reward r + α_PGS·Δ, so that
  // rollouts do not make deliveries that the rewards call guesses.
  double pgs_score(const Probe& before, const State& after, int action, double reward) const {
    return pgs_score(before, outcome(after), action, reward);
  }
  double pgs_score(const Probe& before, const Outcome& after, int action, double reward) const {
    const double delta = shaping_delta(before, after, action);
    return d_.rules.reward_aware_rollouts ? reward + d_.shaping.weight * delta : delta;
  }
  // Rule dead_end_rollouts (timed model): s can never be finished, because a part of its
  // true type is neither mounted, at hand nor in storage (a lost box, a short storage).
  bool dead_end(const State& s) const {
    return dead_end_rollouts_ && !s.complete && (type_mask_[s.type] & ~(s.assembled | s.available | s.stocked)) != 0;
  }
  // The discounted return of `steps` PERCEIVE steps from the dead end s (advanced in
  // place), with RAGE's Δ when `shaped`: the rollout's tail there. Only the worker is
  // simulated: a look's observation changes the PERCEIVE estimates alone, which neither
  // the rewards of a look nor Φ read, so skipping it leaves the return's distribution
  // that of stepping the model (tests/native/test_dead_end.py compares the two).
  double dead_end_return(State& s, int steps, bool shaped, Rng& rng) const;
  // Rule stalled_rollouts: RAGE's rollout policy can only look on from s (see the rule).
  // The type estimate is frozen, so the type test stays failed for every part the true
  // type lacks; each such delivery, its container reliable, scores at most
  // bring_uninformed + α·(−not_goal + uncertain) (one needed part fewer, its container
  // unreliable after the delivery), below the cheapest look's reward.
  bool stalled(const State& s) const;
  // The stalled rollout's tail: dead_end_return, plus α·(−uncertain) for each container
  // that is unreliable now. The policy's inventory looks make those reliable within a
  // few steps and keep them so, while its looks cost what PERCEIVE costs; the worker's
  // moves are simulated as at a dead end. tests/native/test_stalled_rollouts.py checks
  // the tail against stepping the model with the policy itself.
  double stalled_return(State& s, int steps, bool shaped, Rng& rng) const;
  // The guided rollout policy (guided_rollout.cpp): what a robot that knew this
  // sampled world would do next, given the running estimates the rewards read.
  int guided_action(const State& s, Rng& rng) const;
  // RAGE rollout's legal set: PERCEIVE, INSPECT_TYPE while the type is not assumed,
  // INSPECT_INVENTORY, and BRING p for every active part.
  int pgs_actions(const State& s, uint32_t active_parts, int* out) const;
  // RAGE's rollout policy (spec §8): one trial of each pgs_actions action on a copy of
  // s, the maximiser of pgs_score (ties uniformly at random). The search then steps its
  // rollout state with the chosen action afresh. On the timed model with the exact Δ it
  // reads the deliveries by groups of equal score (PolicyTrials), and with rule
  // own_effect_rollouts it scores each trial by the robot's own effect.
  int rollout_policy(const State& s, uint32_t active_parts, Rng& rng) const;
  // The same policy over every trial one by one (rollout_trials' scores, pruned as the
  // policy prunes): the reference the grouped policy is tested against. It draws the
  // same random numbers in the same order and chooses the same action.
  int rollout_policy_per_trial(const State& s, uint32_t active_parts, Rng& rng) const;
  // The one-step trials of the rollout policy: one per candidate, in pgs_actions order
  // (`out` holds kFirstBring + kMaxParts); returns their count.
  int rollout_trials(const State& s, uint32_t active_parts, Rng& rng, RolloutTrial* out) const;
  // The same trials with the deliveries by groups of equal score (timed model, exact Δ;
  // what the rollout policy reads, here without its pruning): the same draws in the
  // same order, every delivery's score its group's. Returns false where groups do not
  // apply (untimed, published Δ) and fills nothing.
  bool rollout_trials(const State& s, uint32_t active_parts, Rng& rng, PolicyTrials& out) const;
  // An upper bound on the score of every delivery trial of rollout_trials from s (the
  // deliveries of active, stocked parts), taken before the trip is sampled: +∞ where
  // the model's rules or rewards give none (untimed, published Δ, unusual signs), −∞
  // when there is no delivery. When it is below the best look's score the rollout
  // policy cannot choose a delivery, so it neither samples the trip nor scores them.
  double delivery_bound(const State& s, uint32_t active_parts) const;

  // Make the running type estimate of s the posterior `p_type` (one per type) combined
  // with the INSPECT_TYPE answers still to come: type_prior = log p_type − the answers'
  // log-likelihood so far, then the cached estimate is refreshed (and the type assumed,
  // sticky, once it passes the entropy test). Why: when every part that tells the
  // types apart is missing, no answer can ever be informative, and a delivery of those
  // parts would stay "uninformed" however sure the belief is (README, "Decision quality").
  void set_type_posterior(State& s, const std::vector<double>& p_type) const;

  // --- Reading the estimates ---
  double p_type(const State& s, int t) const;
  double p_assembled(const State& s, int p) const;
  double p_empty(const State& s, int p) const;
  EstimateSummary estimates(const State& s) const;
  bool entropy_reliable(double p) const;  // the published binary entropy test
  int unreliable_containers(const State& s) const { return unreliable_containers(s.inv_reliable); }
  int unreliable_containers(uint32_t inv_reliable) const {
    return __builtin_popcount(~inv_reliable & all_);
  }

  // The worker's next move from idle, drawing its random numbers in the spec's order
  // (a removal, a pause, a mistaken type, the part).
  WorkerChoice worker_choice(const State& s, Rng& rng) const;

 private:
  void worker_step(State& s, Rng& rng, double& reward, bool& done) const;
  // The part an idle worker reaches for (spec §5: the type, a mistake, up to
  // len(type) + 1 draws with replacement); -1 when every draw hit a mounted part.
  int draw_part(const State& s, Rng& rng) const;
  // Timing: one decision of the worker with the bookkeeping moves folded in.
  void worker_decision(State& s, Rng& rng, double& reward) const;
  StepResult timed_step(State& s, int action, Rng& rng) const;
  // Timing: the worker's decisions during an action (or the terminal step after completion).
  void advance_worker(State& s, int action, Rng& rng, StepResult& out) const;
  void sense(State& s, int action, Rng& rng, StepResult& out) const;  // a perception action
  void bring(State& s, int part, Rng& rng, StepResult& out) const;     // a delivery
  // The type test of a delivery of a type-specific part (bit b): see consistent_types.
  bool type_informed(const State& s, uint32_t b) const;
  // inv_reliable after a delivery of `part` (rule delivery_zeroes_empty).
  uint32_t delivered_reliable(uint32_t inv_reliable, int part) const;
  // The containers whose reliability a delivery of theirs changes (delivered_reliable).
  uint32_t changed_by_delivery(uint32_t inv_reliable) const;
  // inv_reliable after an INSPECT_INVENTORY that saw the parts of `seen`.
  uint32_t inventory_reliable_after(const State& s, uint32_t seen) const;
  // The containers' counts after an answer `seen` (into `out` when given, which may be
  // the counts themselves) and which of them are then reliable.
  uint32_t counted_inventory(const std::array<int16_t, kMaxParts>& evidence, uint32_t seen, int16_t* out) const;
  // The timed trials of rollout_trials (timing on): looks share one sample of the
  // worker's decisions per duration, deliveries one sample of the trip.
  // With `prune` (the rollout policy, not rollout_trials) the deliveries are left out
  // when delivery_bound says none can beat the best look; returns the trials written.
  // With `grouped` (the rollout policy, exact Δ only) the deliveries' scores go there by
  // groups of parts whose score is the same by construction (the same reward kind,
  // unused or not, needed at the arrival or not, reliability changed by the delivery or
  // not), so a step scores a few groups instead of every delivery; the random numbers
  // drawn are the same, in the same order. `out` then holds the looks only.
  int timed_trials(const State& s, const int* actions, int count, Rng& rng, RolloutTrial* out,
                   bool prune, PolicyTrials* grouped) const;
  // delivery_bound for the deliveries of the parts in `brings`.
  double bound_of_deliveries(const State& s, uint32_t brings) const;
  int worker_decisions(int action, Rng& rng) const;
  void advance_worker_by(State& s, int decisions, StepResult& out, Rng& rng) const;
  bool assembled_reliable(const State& s, int p) const;
  void assembled_log_likelihoods(const State& s, int p, double& la, double& lna) const;
  void assembled_log_likelihoods(int yes, int no, double& la, double& lna) const;
  // Φ from its inputs: the goal, the parts needed, the type's and the containers' reliability.
  double potential_of(bool complete, bool type_reliable, int needed, int unreliable) const;
  size_t phi_index(bool complete, bool type_reliable, int needed, int unreliable) const {
    const auto side = static_cast<size_t>(n_ + 1);
    return ((static_cast<size_t>(complete) * 2 + static_cast<size_t>(type_reliable)) * side +
            static_cast<size_t>(needed)) * side + static_cast<size_t>(unreliable);
  }
  void refresh_type(State& s) const;
  // The type estimate's reliability and believed type from evidence counts.
  void type_estimate(const std::array<uint16_t, kMaxTypes>& hits, int answers,
                     const std::array<float, kMaxTypes>& prior, bool& reliable, uint8_t& believed) const;
  bool perturb(State& s, int last_action, uint64_t last_obs, Rng& rng) const;  // spec §7 moves
  bool assist_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const;
  double type_log_likelihoods(const State& s, std::array<double, kMaxTypes>& logl) const;
  double type_log_likelihoods(const std::array<uint16_t, kMaxTypes>& hits, int answers,
                              const std::array<float, kMaxTypes>& prior, std::array<double, kMaxTypes>& logl) const;
  uint64_t noisy_bits(uint32_t mask, Rng& rng) const;

  HotelDescription d_;
  int n_ = 0;
  int k_ = 0;
  uint32_t all_ = 0;
  uint32_t specific_ = 0;  // parts not in every type
  std::array<uint32_t, kMaxTypes> type_mask_{};
  std::array<uint32_t, kMaxTypes> unique_evidence_{};  // assembled parts that point to type t
  std::array<std::array<uint8_t, kMaxParts>, kMaxTypes> type_parts_{};
  std::array<uint8_t, kMaxTypes> type_size_{};
  // P(all len + 1 draws of the worker hit a mounted part) by type and open parts.
  // (As Rng::threshold of that probability.)
  std::array<std::array<uint64_t, kMaxParts + 1>, kMaxTypes> draw_miss_{};
  // Timing: worker decisions per action kind (perceive, type, inventory, bring).
  bool timed_ = false;
  bool dead_end_rollouts_ = false;  // rule dead_end_rollouts, on a timed model
  bool stalled_rollouts_ = false;   // rule stalled_rollouts, where its bound holds (see stalled)
  std::array<int, 4> decisions_whole_{};
  std::array<double, 4> decisions_frac_{};
  std::array<double, 4> discount_{};
  uint32_t storage_ = 0;         // parts with a box in storage at the start
  bool finite_storage_ = false;  // a delivery takes the part's box
  // Bernoulli thresholds of the fixed probabilities (Rng::threshold): the same draws
  // and answers as Rng::bernoulli with these probabilities.
  uint64_t t_accuracy_ = 0, t_mistake_ = 0, t_expertise_ = 0, t_pause_ = 0;
  uint64_t t_bring_lost_ = 0, t_bring_success_ = 0;
  std::array<uint64_t, 4> t_decisions_frac_{};
  std::vector<double> phi_;  // Φ by phi_index
  // Reliability of the PERCEIVE estimate of a part by its counts (yes, no), both < kSmallCounts.
  static constexpr int kSmallCounts = 64;
  int assembled_window_ = 0;  // rule recent_assembled_evidence: |net count| ≤ this (0: rule off)
  std::vector<uint8_t> window_reliable_;  // reliable by net count + window (the rule on)
  std::array<bool, kSmallCounts * kSmallCounts> assembled_reliable_{};
  // Reliability thresholds derived once from α and ε.
  int inv_threshold_ = 0;   // reliable iff |evidence| >= this (0: never reliable)
  double likely_floor_ = 0.0;  // rule consistent_types: a type is still likely from here
  double log_alpha_ = 0, log_miss_ = 0, log_floor_ = 0, logit_threshold_ = 0;
};

}  // namespace agr
