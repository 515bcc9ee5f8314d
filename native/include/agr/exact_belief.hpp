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
// The inventory bits are resolved lazily (exactly, not approximately). Each bit of
// `available` starts as a fair coin, and only four things read or write one bit p: a
// mount attempt of p (the worker's draw never reads `available`), a worker waiting for
// p, a delivery or removal of p (writes it), and INSPECT_INVENTORY (reads them all).
// So, given the rest of a hidden world, the bits nothing has read are still i.i.d.
// fair coins, and a world carries a `known` mask instead of one copy per inventory: a
// bit outside `known` is such a coin (stored as 0). A transition that reads an unknown
// bit splits the world into its two values with half the probability each; a write
// makes the bit known; an inventory look resolves every unknown bit against the
// observation: the observation itself, or it with one of the unknown bits flipped,
// the only vectors of positive likelihood. Those flips are kept as one world whose
// `flip` mask says "exactly one of these bits is wrong, uniformly" (all u of them have
// the same weight), resolved in turn when a bit of it is read. The initial belief is
// then K worlds (one per type), not K × 2^N, and every world of up to 16 parts and 8
// types is supported (the packed key; the validation allows 32 parts, and beyond 16
// the planners keep particles). `lazy_inventory = false` keeps the eager enumeration
// (every bit known from the start), only so tests can compare the two.
//
// The support is capped at `max_states` (the smallest probabilities are dropped and
// their mass reported); a map inside a step that outgrows twice the cap is cut back
// at once, so the cap bounds the step as well. At the default cap 2^20 the support
// holds 32 MB (bytes()) and an update's hash maps peak at ~360 MB (stats().peak_bytes,
// measured on a 16-part, 6-type world; the workshop stays below 10 MB). An
// observation that no state explains (a sensor error outside the model, e.g. two
// wrong bits) does not empty the belief: every bit vector then counts as possible
// with one factor (1 − α)/N per wrong bit, and the event is counted. With unknown
// bits that robust look keeps the completions with at most one unknown bit differing
// from the observation, and counts the rest (relative weight about C(u, 2)·((1 − α)/N)²)
// as pruned mass.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/rng.hpp"

namespace agr {

// The facts of a state that the robot does not see directly.
struct HiddenWorld {
  uint32_t assembled = 0;
  uint32_t available = 0;  // the known bits' values (0 outside `known`)
  uint32_t known = ~0u;    // bits of `available` resolved; the others are fair coins
  // Empty, or at least two known bits of which exactly one, uniformly chosen, differs
  // from `available`: what an inventory look leaves of its one-bit sensor error.
  uint32_t flip = 0;
  uint32_t needed = 0;
  uint8_t type = 0;
  Activity activity = Activity::None;
  uint8_t object = kNoPart;
  WorkerResult result = WorkerResult::Ok;
  bool complete = false;

  // P(part p at hand) in this world.
  double p_at_hand(int p) const {
    const uint32_t b = 1u << p;
    if (!(known & b)) return 0.5;
    const bool stored = (available & b) != 0;
    if (!(flip & b)) return stored ? 1.0 : 0.0;
    const double one = 1.0 / __builtin_popcount(flip);
    return stored ? 1.0 - one : one;
  }
};

struct ExactBeliefStats {
  size_t states = 0;            // hidden states with positive probability now
  size_t peak_states = 0;       // the most held after any update
  double pruned_mass = 0.0;     // probability dropped by the cap and the floor, in total
  int unexplained = 0;          // observations no state explained (robust weighting used)
  int updates = 0;
  size_t peak_bytes = 0;        // the most memory held during an update (support + hash maps)
};

class ExactBelief {
 public:
  // The default cap on the support (the name is from when it bounded the joint space).
  static constexpr size_t kMaxJointStates = size_t{1} << 20;

  // Whether the packed hidden world holds this model: at most 16 parts and 8 types
  // (the validation allows 32 parts). The cap max_states bounds the support.
  static bool supported(const AgrModel& model);

  // lazy_inventory = false: the eager enumeration (every inventory set held from the
  // start), for tests that compare it with the lazy one.
  explicit ExactBelief(const AgrModel& model, size_t max_states = kMaxJointStates,
                       double floor = 1e-13, bool lazy_inventory = true);

  // The initial belief (spec §2): type uniform, each part in the inventory a fair coin
  // (lazy: K worlds with no bit known; eager: K × 2^N worlds).
  void reset();
  // Bayes' rule after the real action and its observation, given that the step was not
  // terminal. Returns false when no state explained the observation.
  bool update(int action, uint64_t observation);
  // A look that was taken and observed nothing (a camera dropout): its time passed, so
  // the worker may have moved; the world is pushed through the look's transition with
  // no likelihood, and the running estimates stay. Skipping the update instead left
  // the belief a look younger than the world: traced, archetypal-faults, seed 5 — the
  // first inventory look's frame was lost while the worker mounted purple, the next two
  // looks saw purple gone from the table, and the belief, which had given the worker
  // one look's time, made purple 99.99 % missing and brought it (redundant).
  // Deliveries always have an outcome: invalid_argument.
  bool elapse(int action);

  // Make the common running type estimate read this posterior (AgrModel::set_type_posterior):
  // for a planner whose rewards should judge "informed" by everything observed.
  void type_estimate_from_posterior() { m_.set_type_posterior(base_, p_type()); }

  // One root state: hidden facts drawn from the posterior, the common estimates.
  AgrState sample(Rng& rng) const;
  void sample(size_t count, Rng& rng, std::vector<AgrState>& out) const;

  // Marginals of the posterior.
  std::vector<double> p_type() const;
  std::vector<double> p_assembled() const;
  std::vector<double> p_empty() const;  // an unknown bit counts 0.5
  std::vector<double> p_needed() const;
  double p_complete() const;

  // The support, for tests and diagnostics: hidden facts and their probabilities.
  size_t size() const { return keys_.size(); }
  // world(i).available holds the known bits only: the others are fair coins.
  HiddenWorld world(size_t i) const { return unpack(keys_[i]); }
  double probability(size_t i) const { return probs_[i]; }
  const AgrState& estimates() const { return base_; }
  const ExactBeliefStats& stats() const { return stats_; }
  bool lazy_inventory() const { return lazy_; }
  const AgrModel& model() const { return m_; }
  // The memory the support holds now (keys, probabilities, cumulative sums).
  size_t bytes() const {
    return keys_.capacity() * sizeof(Key) + probs_.capacity() * sizeof(double) +
           cumulative_.capacity() * sizeof(double);
  }

  // The hidden facts' distribution after one step of `action` from `world`, with the
  // observation's likelihood applied (observation ignored when `weigh` is false): the
  // model's transition, enumerated. Exposed so a test can compare it with sampled steps.
  // A complete world yields nothing (its step is terminal). `world.known` may leave bits
  // unresolved; the result resolves what the step reads.
  void transition(const HiddenWorld& world, int action, uint64_t observation, bool weigh,
                  std::vector<std::pair<HiddenWorld, double>>& out) const;

 private:
  // A packed hidden world: lo the facts (61 bits, as before), hi the `known` and
  // `flip` masks.
  struct Key {
    uint64_t lo = 0;
    uint64_t hi = 0;
    bool operator==(const Key& o) const { return lo == o.lo && hi == o.hi; }
    bool operator<(const Key& o) const { return lo != o.lo ? lo < o.lo : hi < o.hi; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      // splitmix64's finaliser over both words: the low bits of lo are the assembled
      // set, so an identity hash would crowd the buckets.
      uint64_t z = k.lo ^ (k.hi * 0x9E3779B97F4A7C15ull);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      return static_cast<size_t>(z ^ (z >> 31));
    }
  };
  Key pack(const HiddenWorld& h) const;
  HiddenWorld unpack(const Key& key) const;
  AgrState compose(const HiddenWorld& h) const;
  // The weights of a step's worlds: open addressing with linear probing, load ≤ 1/2
  // (std::unordered_map spent half the update walking its bucket chains). The
  // entries read as pairs: `first` the key, `second` the weight.
  class Distribution {
   public:
    struct Entry {
      Key first;
      double second = 0.0;
    };
    template <class E>
    class Iter {
     public:
      Iter(E* p, E* end) : p_(p), end_(end) { skip(); }
      E& operator*() const { return *p_; }
      E* operator->() const { return p_; }
      Iter& operator++() {
        ++p_;
        skip();
        return *this;
      }
      bool operator!=(const Iter& o) const { return p_ != o.p_; }
      bool operator==(const Iter& o) const { return p_ == o.p_; }

     private:
      void skip() {
        while (p_ != end_ && p_->first.lo == kEmpty) ++p_;
      }
      E* p_;
      E* end_;
    };
    size_t size() const { return size_; }
    size_t capacity() const { return slots_.size(); }
    void reserve(size_t n) {
      if (2 * n > slots_.size()) rehash(n);
    }
    double& operator[](const Key& k) {
      if (2 * (size_ + 1) > slots_.size()) rehash(size_ + 1);
      Entry* e = probe(k);
      if (e->first.lo == kEmpty) {
        e->first = k;
        e->second = 0.0;
        ++size_;
      }
      return e->second;
    }
    const Entry* find(const Key& k) const {
      if (slots_.empty()) return nullptr;
      const Entry* e = const_cast<Distribution*>(this)->probe(k);
      return e->first.lo == kEmpty ? nullptr : e;
    }
    void clear() {
      slots_.clear();
      size_ = 0;
    }
    Iter<Entry> begin() { return {slots_.data(), slots_.data() + slots_.size()}; }
    Iter<Entry> end() { return {slots_.data() + slots_.size(), slots_.data() + slots_.size()}; }
    Iter<const Entry> begin() const { return {slots_.data(), slots_.data() + slots_.size()}; }
    Iter<const Entry> end() const { return {slots_.data() + slots_.size(), slots_.data() + slots_.size()}; }

   private:
    // No world packs to this: its unused top bits are set.
    static constexpr uint64_t kEmpty = ~uint64_t{0};
    Entry* probe(const Key& k) {
      const size_t mask = slots_.size() - 1;
      for (size_t i = KeyHash{}(k) & mask;; i = (i + 1) & mask) {
        Entry& e = slots_[i];
        if (e.first.lo == kEmpty || e.first == k) return &e;
      }
    }
    void rehash(size_t n) {
      size_t cap = 16;
      while (cap < 2 * n) cap *= 2;
      std::vector<Entry> old(cap);
      for (Entry& e : old) e.first.lo = kEmpty;
      old.swap(slots_);
      for (const Entry& e : old) {
        if (e.first.lo == kEmpty) continue;
        *probe(e.first) = e;
      }
    }
    std::vector<Entry> slots_;
    size_t size_ = 0;
  };
  // Call f(world, probability) for each value of inventory bit `part`: split in half
  // when it is unknown, by 1/|flip| when it is in the flip set; known and out of the
  // flip set in every world f sees.
  template <class F>
  void resolve(const HiddenWorld& h, double p, int part, F&& f) const;
  // The inventory look's likelihood applied to one world, resolving its unknown bits:
  // emits the completions it keeps, adds the robust look's left-out weight to cut_.
  template <class Emit>
  void weigh_inventory(const HiddenWorld& h, double p, uint64_t observation, Emit& emit) const;
  double bits_likelihood(int wrong, bool robust) const;
  size_t map_bytes(const Distribution& d) const;
  // Cut a map back to the max_states_ largest weights, the rest added to cut_.
  void trim(Distribution& d) const;
  // One step of every world of `in` (unnormalised; observation weighed if `weigh`).
  bool advance(int action, uint64_t observation, bool observed);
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
  bool lazy_ = true;
  std::vector<Key> keys_;       // packed hidden worlds
  std::vector<double> probs_;   // their probabilities (sum 1)
  std::vector<double> cumulative_;
  mutable bool robust_ = false;  // during an update: weigh with the robust likelihood
  mutable double cut_ = 0.0;     // during an update: weight left out (robust look, the cap)
  mutable size_t work_bytes_ = 0;  // during an update: the largest hash map's memory
  ExactBeliefStats stats_;
};

}  // namespace agr
