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
enum class Activity : uint8_t { None, Wait, Assemble, Remove };
enum class WorkerResult : uint8_t { Ok, Fail, Done };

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
// whatever it changed, and the model may be timed (Timing).
enum class Profile : uint8_t { Ecmr2025, Assist };

// How INSPECT_TYPE answers and when a delivery counts as informed about the type.
// Published (the K = 2 preset, spec §4, §6): informative only when exactly one type
// owns an assembled type-specific part; a type-specific delivery is informed once the
// type is assumed (sticky) and the believed type uses the part.
// Consistent (any K): informative whenever what is assembled rules out some type but
// not all (1 ≤ |consistent types| < K; for K = 2 the same as published); a delivery is
// informed when every still-likely type (running estimate ≥ 1 − p*, p* the entropy
// test's bound, 0.110 at ε = 0.5) uses the part, so a type with no part of its own can
// be recognised and a part shared by the remaining candidates may be brought early.
enum class TypeRule : uint8_t { Published, Consistent };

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
  Profile profile = Profile::Ecmr2025;
  TypeRule type_rule = TypeRule::Published;
  std::vector<std::string> part_names;
  std::vector<std::string> type_names;
  std::vector<std::vector<int>> types;  // part indices per type (order kept: the worker samples it)
  double accuracy = 0.85;
  double expertise = 0.9;
  double pause = 0.25;
  double bring_success = 1.0;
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
  uint8_t likely_types = 0;   // cached: types whose estimate is >= 1 − p* (TypeRule::Consistent)
};

// The quantities of a state that RAGE's Δ reads before a step (spec §8), so that
// shaping needs no copy of the state.
struct ShapingProbe {
  uint32_t needed = 0;
  bool type_reliable = false;
  int inv_unreliable = 0;
  double phi = 0.0;  // assist profile: Φ(s), for the exact potential difference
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

  void sample_initial(State& s, Rng& rng) const;
  StepResult step(State& s, int action, Rng& rng) const;
  bool local_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const;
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
  double potential(const State& s) const;
  Probe probe(const State& s) const {
    const double phi = d_.profile == Profile::Assist ? potential(s) : 0.0;
    return {s.needed, s.type_reliable, unreliable_containers(s), phi};
  }
  double shaping_delta(const Probe& before, const State& after, int action) const;
  double shaping_weight() const { return d_.shaping.weight; }
  // What RAGE's rollout policy maximises over the one-step trials: Δ in the published
  // model; under 'assist' the shaped reward r + α_PGS·Δ, so that rollouts do not make
  // deliveries that the rewards call guesses (the published rollouts ignore rewards).
  double pgs_score(const Probe& before, const State& after, int action, double reward) const {
    const double delta = shaping_delta(before, after, action);
    return d_.profile == Profile::Assist ? reward + d_.shaping.weight * delta : delta;
  }
  // The guided rollout policy (guided_rollout.cpp): what a robot that knew this
  // sampled world would do next, given the running estimates the rewards read.
  int guided_action(const State& s, Rng& rng) const;
  // RAGE rollout's legal set: PERCEIVE, INSPECT_TYPE while the type is not assumed,
  // INSPECT_INVENTORY, and BRING p for every active part.
  int pgs_actions(const State& s, uint32_t active_parts, int* out) const;

  // --- Reading the estimates ---
  double p_type(const State& s, int t) const;
  double p_assembled(const State& s, int p) const;
  double p_empty(const State& s, int p) const;
  EstimateSummary estimates(const State& s) const;
  bool entropy_reliable(double p) const;  // the published binary entropy test
  int unreliable_containers(const State& s) const {
    return __builtin_popcount(~s.inv_reliable & all_);
  }

 private:
  void worker_step(State& s, Rng& rng, double& reward, bool& done) const;
  // The part an idle worker reaches for (spec §5: the type, a mistake, up to
  // len(type) + 1 draws with replacement); -1 when every draw hit a mounted part.
  int draw_part(const State& s, Rng& rng) const;
  // Timing: one decision of the worker with the bookkeeping moves folded in.
  void worker_decision(State& s, Rng& rng, double& reward) const;
  StepResult timed_step(State& s, int action, Rng& rng) const;
  void sense(State& s, int action, Rng& rng, StepResult& out) const;  // a perception action
  void bring(State& s, int part, Rng& rng, StepResult& out) const;     // a delivery
  // The type rule of a delivery of a type-specific part (bit b): see TypeRule.
  bool type_informed(const State& s, uint32_t b) const;
  bool assembled_reliable(const State& s, int p) const;
  void refresh_type(State& s) const;
  bool perturb(State& s, int last_action, uint64_t last_obs, Rng& rng) const;  // spec §7 moves
  bool assist_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const;
  double type_log_likelihoods(const State& s, std::array<double, kMaxTypes>& logl) const;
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
  // Timing: worker decisions per action kind (perceive, type, inventory, bring).
  bool timed_ = false;
  std::array<int, 4> decisions_whole_{};
  std::array<double, 4> decisions_frac_{};
  std::array<double, 4> discount_{};
  uint32_t storage_ = 0;         // parts with a box in storage at the start
  bool finite_storage_ = false;  // a delivery takes the part's box
  // Reliability thresholds derived once from α and ε.
  int inv_threshold_ = 0;   // reliable iff |evidence| >= this (0: never reliable)
  double likely_floor_ = 0.0;  // TypeRule::Consistent: a type is still likely from here
  double log_alpha_ = 0, log_miss_ = 0, log_floor_ = 0, logit_threshold_ = 0;
};

}  // namespace agr
