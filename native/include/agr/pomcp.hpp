// POMCP (Silver & Veness 2010) and RAGE (POMCP + potential-based goal shaping and
// goal-driven rollouts), as the spec describes them (§7, §8), over any domain
// (see domain.hpp). One class, configured by SearchParams: POMCP is
// {shaping = false, pgs_rollouts = false}; RAGE is {true, true}.
//
// Parallel search is root parallelisation: `threads` SearchTrees, each with its own
// random stream (seeded from the planner's seed and the tree's index), search from the
// same root particles with an equal share of the simulations; the root statistics are
// merged (visits summed, values visit-weighted) to choose the action, and the next
// belief is the trees' depth-1 particles of h·a·o in tree order. A search is therefore
// deterministic for a seed and a thread count whenever it is budgeted in simulations.
// Root parallelisation needs no locks in the hot loop and, unlike tree parallelisation
// with virtual loss, keeps each tree's statistics those of plain POMCP.
//
// Sequential halving at the root (SearchParams::root_halving) runs on the merged root
// statistics: each round's share of every surviving action is split over the trees
// (the first trees take the remainder), the trees run it in parallel, and the merged
// values decide which half goes on. It is deterministic for a seed and a thread count,
// and with one tree it is the single-tree halving exactly.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

#include "agr/domain.hpp"
#include "agr/rng.hpp"
#include "agr/search_tree.hpp"

namespace agr {

struct ActionStats {
  int action = 0;
  uint32_t visits = 0;
  double value = 0.0;
};

struct Diagnostics {
  int action = -1;
  bool random_fallback = false;  // out of particles: acted uniformly at random
  bool stopped = false;          // the search ended early on a stop request
  std::vector<ActionStats> actions;
  long simulations = 0;          // simulations run by this search (all threads)
  long reused_visits = 0;        // root visits kept from the previous search (reuse)
  int threads = 1;
  double seconds = 0.0;
  size_t tree_nodes = 0;
  size_t particle_capacity = 0;   // states the trees' depth-1 particle sets hold storage for
  int max_tree_depth = 0;
  size_t particles = 0;
  std::vector<double> relevance;  // IRE group values (empty when IRE is off)
  uint32_t active_parts = 0;      // IRE: action groups (parts) a delivery may target
};

// The number of search threads `requested` means: 0 is every core of this machine.
inline int resolve_threads(int requested) {
  if (requested < 0) throw std::invalid_argument("threads: must be 0 (all cores) or more");
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(cores);
}

template <class D>
class Pomcp {
 public:
  using State = typename D::State;
  using Tree = SearchTree<D>;

  Pomcp(const D& domain, SearchParams params, uint64_t seed)
      : d_(domain), p_(params), rng_(seed), anchor_rng_(seed ^ 0x9E3779B97F4A7C15ull), seed_(seed),
        num_actions_(domain.num_actions()) {
    if (p_.max_depth < 1) throw std::invalid_argument("max_depth: must be at least 1");
    if (p_.exploration < 0) throw std::invalid_argument("exploration: must be >= 0");
    if (num_actions_ < 1 || num_actions_ > 64)
      throw std::invalid_argument("actions: a domain needs 1 to 64 actions");
    if constexpr (!D::kHasShaping) {
      if (p_.shaping || p_.pgs_rollouts || p_.ire)
        throw std::invalid_argument("shaping: this domain has no goal potential (use POMCP)");
    }
    make_trees(p_.threads);
  }

  // Search on `requested` threads from now on (0: every core); a change of the count
  // clears the trees, whose streams are derived from the seed and the count.
  void set_threads(int requested) {
    if (resolve_threads(requested) != static_cast<int>(trees_.size())) {
      make_trees(requested);
      clear_trees();
    }
  }

  // Draw a fresh initial belief of `num_particles` samples and clear the trees.
  void reset(long num_particles) {
    if (num_particles < 1) throw std::invalid_argument("particles: must be at least 1");
    particles_.assign(static_cast<size_t>(num_particles), State{});
    for (auto& s : particles_) d_.sample_initial(s, rng_);
    out_of_particles_ = false;
    last_simulations_ = num_particles;
    init_relevance();
    clear_trees();
  }

  // Make the belief `count` copies of one state (a fully observed world: the
  // reference planner that is told the truth) and clear the trees.
  void set_particles(const State& s, long count) {
    if (count < 1) throw std::invalid_argument("particles: must be at least 1");
    particles_.assign(static_cast<size_t>(count), s);
    out_of_particles_ = false;
    clear_trees();
  }

  // Replace the root belief with these particles (sampled from a belief kept outside
  // the search, e.g. the exact one) and clear every tree.
  void set_particles(std::vector<State> particles) {
    particles_ = std::move(particles);
    out_of_particles_ = particles_.empty();
    clear_trees();
  }

  // The same, with the root restricted to the legal actions in `root_mask` (bit a:
  // action a), for a planner that rules some root actions out from a belief kept
  // outside the search (bayes-rage's delivery rules); a mask that leaves no legal
  // action is ignored. Below the root every legal action stays open.
  void set_particles(std::vector<State> particles, uint64_t root_mask) {
    set_particles(std::move(particles));
    if (particles_.empty() || (last_legal_ & root_mask) == 0) return;
    for (auto& t : trees_) t.clear(last_legal_ & root_mask);
  }

  // Search from the current belief and return the chosen action. Stops after
  // `simulations` simulations in all (<= 0: no limit), `time_limit` seconds (<= 0:
  // none) or a stop request, whichever comes first.
  int plan(long simulations, double time_limit, Diagnostics* diag) {
    if (simulations <= 0 && time_limit <= 0)
      throw std::invalid_argument("budget: give a simulation count or a time limit > 0");
    SearchLimits limits;
    limits.start = std::chrono::steady_clock::now();
    limits.time_limit = time_limit;
    limits.stop = &stop_;
    Diagnostics local;
    Diagnostics& out = diag ? *diag : local;
    out = Diagnostics{};
    out.particles = particles_.size();
    out.threads = p_.threads;
    if (particles_.empty()) {
      out.random_fallback = true;
      stop_.store(false, std::memory_order_relaxed);
      // Uniformly among the actions that were legal when the belief was last known
      // (a delivery whose box is gone stays illegal without particles too).
      const uint64_t all = num_actions_ >= 64 ? ~0ull : (1ull << num_actions_) - 1;
      const uint64_t mask = (last_legal_ & all) ? (last_legal_ & all) : all;
      uint32_t pick = rng_.below(static_cast<uint32_t>(__builtin_popcountll(mask)));
      for (int a = 0; a < num_actions_; ++a)
        if (((mask >> a) & 1u) && pick-- == 0) out.action = a;
      return out.action;
    }
    const auto count = static_cast<long>(trees_.size());
    std::vector<long> done(trees_.size(), 0);
    std::vector<char> stopped(trees_.size(), 0);
    for (auto& t : trees_) out.reused_visits += t.root_visits();
    int halving_choice = -1;
    if (p_.root_halving && simulations > 0) {
      halving_choice = halving(simulations, limits, done, stopped);
    } else {
      for_each_tree([&](size_t i) {
        SearchLimits own = limits;
        if (simulations > 0) {  // an equal share; the first trees take the remainder
          own.simulations = simulations / count + (static_cast<long>(i) < simulations % count ? 1 : 0);
          if (own.simulations == 0) return;
        }
        bool was_stopped = false;
        done[i] = trees_[i].search(particles_, own, active_parts_, was_stopped);
        stopped[i] = was_stopped;
      });
    }
    stop_.store(false, std::memory_order_relaxed);
    for (size_t i = 0; i < trees_.size(); ++i) {
      out.simulations += done[i];
      out.stopped = out.stopped || stopped[i];
      out.tree_nodes += trees_[i].nodes();
      out.particle_capacity += trees_[i].particle_capacity();
      out.max_tree_depth = std::max(out.max_tree_depth, trees_[i].max_depth());
    }
    last_simulations_ = out.simulations;
    merge_features();
    out.actions = merged_root();
    out.action = halving_choice >= 0 ? halving_choice : greedy(out.actions);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - limits.start).count();
    out.relevance = relevance_;
    out.active_parts = active_parts_;
    return out.action;
  }

  // Move the belief to the child h·a·o, reinvigorate it, and keep (reuse) or clear the
  // trees. Returns false when no particle is left (the planner then acts at random).
  bool update(int action, uint64_t observation) {
    if (action < 0 || action >= num_actions_)
      throw std::invalid_argument("action: out of range");
    if (!particles_.empty()) anchor_ = particles_.front();
    std::vector<State> next;
    for (auto& t : trees_) t.take_particles(action, observation, next);
    if (!particles_.empty()) {
      long wanted = p_.transforms >= 0 ? p_.transforms : std::max(1L, last_simulations_ / 16);
      // A floor for a belief that must last (the robot's planners): a thin set of
      // depth-1 particles is refilled up to min_particles, each try a transform.
      wanted = std::max(wanted, static_cast<long>(p_.min_particles) - static_cast<long>(next.size()));
      reinvigorate(action, observation, wanted, next);
    }
    if (p_.ire) update_relevance();
    particles_ = std::move(next);
    if (particles_.empty()) {
      // Without a belief, one state follows the real actions so that the random
      // fallback still knows the legal actions (a delivered box stays gone).
      out_of_particles_ = true;
      d_.step(anchor_, action, anchor_rng_);
      last_legal_ = d_.legal_actions(anchor_);
    }
    if (p_.reuse && !particles_.empty()) {
      const uint64_t legal = last_legal_ = d_.legal_actions(particles_.front());
      for (auto& t : trees_) t.reroot(action, observation, legal);
    } else {
      clear_trees();
    }
    return !particles_.empty();
  }

  // IRE told the truth: the action groups (parts) a delivery may target from now on,
  // at the root and in the rollouts, instead of those IRE estimates (it needs
  // params.ire). For a planner that knows which deliveries can help: the omniscient
  // reference, which only brings parts the worker's true type misses.
  void set_active_groups(uint32_t groups) {
    if (!p_.ire) throw std::invalid_argument("active parts: the planner needs ire on");
    active_parts_ = groups;
  }

  // Ask a running plan() (on another thread) to end after the simulations in progress;
  // plan() clears the request when it returns. The belief is never touched by plan().
  void stop() { stop_.store(true, std::memory_order_relaxed); }

  const std::vector<State>& particles() const { return particles_; }
  bool out_of_particles() const { return out_of_particles_; }
  const SearchParams& params() const { return p_; }
  const D& domain() const { return d_; }
  // Visits at the trees' roots now (after an update with reuse: the visits kept).
  long root_visits() const {
    long total = 0;
    for (const auto& t : trees_) total += t.root_visits();
    return total;
  }

 private:
  void make_trees(int requested) {
    p_.threads = resolve_threads(requested);
    if (p_.threads > 256) throw std::invalid_argument("threads: at most 256");
    trees_.clear();
    Rng seeds(seed_ ^ 0x5EA7C4E5u);
    for (int i = 0; i < p_.threads; ++i) trees_.emplace_back(d_, p_, seeds.fork());
  }

  // Run fn(i) for every tree i: on the calling thread with one tree, else one thread
  // per tree; an exception of any tree is rethrown once all have ended.
  template <class F>
  void for_each_tree(F&& fn) {
    if (trees_.size() == 1) {
      fn(size_t{0});
      return;
    }
    std::vector<std::exception_ptr> errors(trees_.size());
    std::vector<std::thread> workers;
    workers.reserve(trees_.size());
    for (size_t i = 0; i < trees_.size(); ++i) {
      workers.emplace_back([&, i] {
        try {
          fn(i);
        } catch (...) {
          errors[i] = std::current_exception();
        }
      });
    }
    for (auto& w : workers) w.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  // Add `wanted` transforms of the previous root's particles to `next` (spec §7). With
  // several trees the transforms are split among as many threads, each on its own
  // stream forked from the planner's, and appended in thread order: the same seed and
  // thread count give the same belief. After an inventory look from the prior a
  // transform takes ~400 attempts (2 s for 16 384 of them on one thread before this).
  void reinvigorate(int action, uint64_t observation, long wanted, std::vector<State>& next) {
    // The particles that may explain the observation at all (domain.hpp, may_explain):
    // an attempt that draws any other is rejected whatever its step, so an attempt
    // draws a candidate with probability q and the failures before one are geometric.
    // Skipping them by one draw leaves each transform's distribution as it was (and,
    // when every particle is a candidate, its random numbers too).
    std::vector<uint32_t> candidates;
    candidates.reserve(particles_.size());
    for (size_t i = 0; i < particles_.size(); ++i)
      if (d_.may_explain(particles_[i], action, observation)) candidates.push_back(static_cast<uint32_t>(i));
    if (candidates.empty()) return;  // no attempt can succeed
    const auto count = static_cast<uint32_t>(candidates.size());
    const double q = static_cast<double>(count) / static_cast<double>(particles_.size());
    const double log_miss = q < 1.0 ? std::log1p(-q) : 0.0;
    auto transform = [&](Rng& rng, std::vector<State>& out) {
      for (long left = p_.transform_attempts; left > 0; --left) {
        if (q < 1.0) {
          const double skipped = std::floor(std::log(1.0 - rng.uniform()) / log_miss);
          if (skipped >= static_cast<double>(left)) return;  // every attempt left fails
          left -= static_cast<long>(skipped);
        }
        State s = particles_[candidates[rng.below(count)]];
        d_.step(s, action, rng);
        if (d_.local_move(s, action, observation, rng)) {
          out.push_back(s);
          return;
        }
      }
    };
    const auto threads = static_cast<long>(trees_.size());
    if (threads == 1 || wanted < 2 * threads) {
      for (long i = 0; i < wanted; ++i) transform(rng_, next);
      return;
    }
    std::vector<Rng> streams;
    for (long t = 0; t < threads; ++t) streams.emplace_back(rng_.fork());
    std::vector<std::vector<State>> found(static_cast<size_t>(threads));
    for_each_tree([&](size_t t) {
      const long begin = wanted * static_cast<long>(t) / threads;
      const long end = wanted * static_cast<long>(t + 1) / threads;
      found[t].reserve(static_cast<size_t>(end - begin));
      for (long i = begin; i < end; ++i) transform(streams[t], found[t]);
    });
    for (const auto& part : found) next.insert(next.end(), part.begin(), part.end());
  }

  // Sequential halving over the root's legal (IRE: active) actions on the merged root
  // statistics; adds each tree's simulations to done[i] and returns the decision.
  int halving(long simulations, const SearchLimits& limits, std::vector<long>& done,
              std::vector<char>& stopped) {
    const uint64_t legal = trees_.front().root_legal();
    std::vector<int> alive;
    for (int a = 0; a < num_actions_; ++a) {
      if (!((legal >> a) & 1u)) continue;
      if constexpr (D::kHasShaping) {
        if (p_.ire) {
          const int group = D::action_group(a);
          if (group >= 0 && !((active_parts_ >> group) & 1u)) continue;
        }
      }
      alive.push_back(a);
    }
    if (alive.empty()) alive.push_back(0);
    int rounds = 0;
    for (size_t n = alive.size(); n > 1; n = (n + 1) / 2) ++rounds;
    rounds = std::max(rounds, 1);
    const auto count = static_cast<long>(trees_.size());
    for (auto& t : trees_) t.start_plan();
    long total = 0;
    for (int round = 0; round < rounds; ++round) {
      // This round's budget, split evenly over the actions (the first take the
      // remainder) and each action's share over the trees (likewise); the last round
      // spends everything left, so the search runs exactly `simulations`.
      const long budget = round == rounds - 1 ? simulations - total : (simulations - total) / (rounds - round);
      const auto n = static_cast<long>(alive.size());
      std::vector<long> ran(trees_.size(), 0);
      for_each_tree([&](size_t t) {
        for (long i = 0; i < n; ++i) {
          const long share = budget / n + (i < budget % n ? 1 : 0);
          const long own = share / count + (static_cast<long>(t) < share % count ? 1 : 0);
          if (own == 0) continue;
          bool was_stopped = false;
          ran[t] += trees_[t].search_action(particles_, alive[static_cast<size_t>(i)], own, limits,
                                            active_parts_, was_stopped);
          if (was_stopped) stopped[t] = 1;
        }
      });
      for (size_t t = 0; t < trees_.size(); ++t) {
        done[t] += ran[t];
        total += ran[t];
      }
      const std::vector<ActionStats> merged = merged_root();
      std::stable_sort(alive.begin(), alive.end(), [&](int x, int y) {
        return merged[static_cast<size_t>(x)].value > merged[static_cast<size_t>(y)].value;
      });
      if (alive.size() > 1) alive.resize((alive.size() + 1) / 2);
    }
    return alive.front();
  }

  void clear_trees() {
    if (!particles_.empty()) last_legal_ = d_.legal_actions(particles_.front());
    const uint64_t legal = particles_.empty() ? ~0ull : last_legal_;
    for (auto& t : trees_) t.clear(legal);
  }

  // The trees' root statistics merged: visits summed, values weighted by visits.
  std::vector<ActionStats> merged_root() const {
    std::vector<ActionStats> merged;
    for (int a = 0; a < num_actions_; ++a) {
      ActionStats m{a, 0, 0.0};
      double weighted = 0.0;
      for (const auto& t : trees_) {
        const auto& q = t.root_action(a);
        m.visits += q.visits;
        weighted += q.value * q.visits;
      }
      m.value = m.visits > 0 ? weighted / m.visits : 0.0;
      merged.push_back(m);
    }
    return merged;
  }

  // The final choice: the best mean value among the root's legal (and, under IRE,
  // active) actions; untried actions count as 0, the tree's prior; ties at random.
  int greedy(const std::vector<ActionStats>& stats) {
    const uint64_t legal = trees_.front().root_legal();
    double best = -std::numeric_limits<double>::infinity();
    int choice = -1;
    uint32_t ties = 0;
    for (const auto& s : stats) {
      if (!((legal >> s.action) & 1u)) continue;
      if (p_.ire) {
        const int group = D::action_group(s.action);
        if (group >= 0 && !((active_parts_ >> group) & 1u)) continue;
      }
      if (s.value > best) {
        best = s.value;
        choice = s.action;
        ties = 1;
      } else if (s.value == best && rng_.below(++ties) == 0) {
        choice = s.action;
      }
    }
    return choice < 0 ? 0 : choice;
  }

  // --- IRE: relevance estimation of action groups (spec §8, an option) ---
  void init_relevance() {
    relevance_.clear();
    features_.clear();
    active_parts_ = 0;
    if constexpr (D::kHasShaping) {
      active_parts_ = d_.all_groups();
      if (p_.ire) {
        features_.assign(static_cast<size_t>(d_.num_groups()), Feature{});
        relevance_.assign(static_cast<size_t>(d_.num_groups()), 0.0);
      }
    }
  }

  // The trees' feature values of the last search, added to the decayed history.
  void merge_features() {
    if (!p_.ire) return;
    for (auto& t : trees_) {
      auto& own = t.features();
      for (size_t g = 0; g < own.size() && g < features_.size(); ++g) features_[g].merge(own[g]);
      own.clear();
    }
  }

  void update_relevance() {
    uint32_t active = 0;
    for (size_t p = 0; p < features_.size(); ++p) {
      const Feature& f = features_[p];
      const double value = f.count == 0 ? -8.0 : (f.mean <= 0.0 ? f.mean : f.mean * f.mean);
      relevance_[p] = value;
      if (value >= -6.0) active |= 1u << p;
    }
    if (active == 0 && !features_.empty())
      active = 1u << rng_.below(static_cast<uint32_t>(features_.size()));
    active_parts_ = active;
    for (auto& f : features_) {
      if (f.count == 0) continue;
      f.mean *= 0.1;
      f.count = 1;
    }
  }

  const D& d_;
  SearchParams p_;
  Rng rng_;
  Rng anchor_rng_;
  uint64_t seed_;
  int num_actions_;
  std::vector<Tree> trees_;
  std::vector<State> particles_;
  bool out_of_particles_ = false;
  long last_simulations_ = 1;
  std::atomic<bool> stop_{false};
  uint64_t last_legal_ = ~0ull;  // legal actions of the root, or of anchor_ without particles
  State anchor_{};               // the last belief's first particle, stepped on without one
  std::vector<Feature> features_;
  std::vector<double> relevance_;
  uint32_t active_parts_ = 0;
};

}  // namespace agr
