// POMCP (Silver & Veness 2010) and RAGE (POMCP + potential-based goal shaping and
// goal-driven rollouts), as the spec describes them (§7, §8), over any domain
// (see domain.hpp). One class, configured by SearchParams: POMCP is
// {shaping = false, pgs_rollouts = false}; RAGE is {true, true}.
//
// Memory: the search tree lives in three flat arrays (value nodes, action nodes,
// observation edges) addressed by index, reused between decisions, so a search
// allocates nothing per simulation once the arrays have grown. Particles are kept
// only at the root and at depth 1 (the next root's belief).
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "agr/domain.hpp"
#include "agr/rng.hpp"

namespace agr {

struct SearchParams {
  double exploration = 30.0;   // UCB1 constant c (the reward range)
  int max_depth = 458;         // tree plus rollout (log 0.01 / log γ for γ = 0.99)
  int expand_count = 1;        // an observation child is created on this visit + 1
  bool shaping = false;        // RAGE: r' = r + w·Δ in tree and rollouts
  bool pgs_rollouts = false;   // RAGE: greedy potential-guided rollouts
  bool ire = false;            // RAGE option: relevance estimation of parts
  int transforms = -1;         // reinvigoration per update; -1: max(1, S/16)
  int transform_attempts = 1000;  // attempts per transform
  // Root rule (beyond the paper): sequential halving over the root actions instead of
  // UCB1 when the budget is a simulation count. Every legal root action gets the same
  // share in the first round, the better half goes on, and so on; the last one left is
  // the decision. UCB1 lets the first-explored action grow a deep subtree whose value
  // outruns the others', which come from weaker rollouts.
  bool root_halving = false;
  // Rollout policy (beyond the paper): the domain's guided_action, which acts on the
  // rollout state's true world (see guided_rollout.cpp); overrides pgs_rollouts.
  bool guided_rollouts = false;
  // Backup (beyond the paper): > 0 returns, from a node below the root, the best value
  // among its actions with at least this many visits instead of the sampled return.
  // UCB1 tries every action of every new node, and with 2^N observations a look opens
  // many new nodes: the mean return under a look is dragged down by the deliveries
  // tried there, a delivery's (one observation) is not. 0: the published mean backup.
  int max_backup = 0;
};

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
  long simulations = 0;
  double seconds = 0.0;
  size_t tree_nodes = 0;
  int max_tree_depth = 0;
  size_t particles = 0;
  std::vector<double> relevance;  // IRE part values (empty when IRE is off)
  uint32_t active_parts = 0;      // IRE: parts a delivery may target
};

template <class D>
class Pomcp {
 public:
  using State = typename D::State;
  static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

  Pomcp(const D& domain, SearchParams params, uint64_t seed)
      : d_(domain), p_(params), rng_(seed), anchor_rng_(seed ^ 0x9E3779B97F4A7C15ull),
        num_actions_(domain.num_actions()) {
    if (p_.max_depth < 1) throw std::invalid_argument("max_depth: must be at least 1");
    if (p_.exploration < 0) throw std::invalid_argument("exploration: must be >= 0");
    if (num_actions_ < 1 || num_actions_ > 64)
      throw std::invalid_argument("actions: a domain needs 1 to 64 actions");
    if constexpr (!D::kHasShaping) {
      if (p_.shaping || p_.pgs_rollouts || p_.ire)
        throw std::invalid_argument("shaping: this domain has no goal potential (use POMCP)");
    }
    buffer_.resize(static_cast<size_t>(num_actions_));
  }

  // Draw a fresh initial belief of `num_particles` samples and clear the tree.
  void reset(long num_particles) {
    if (num_particles < 1) throw std::invalid_argument("particles: must be at least 1");
    particles_.assign(static_cast<size_t>(num_particles), State{});
    for (auto& s : particles_) d_.sample_initial(s, rng_);
    out_of_particles_ = false;
    last_simulations_ = num_particles;
    init_relevance();
    clear_tree();
  }

  // Search from the current belief and return the chosen action. Stops after
  // `simulations` simulations (<= 0: no limit) or `time_limit` seconds (<= 0: none).
  int plan(long simulations, double time_limit, Diagnostics* diag) {
    if (simulations <= 0 && time_limit <= 0)
      throw std::invalid_argument("budget: give a simulation count or a time limit > 0");
    const auto start = std::chrono::steady_clock::now();
    Diagnostics local;
    Diagnostics& out = diag ? *diag : local;
    out = Diagnostics{};
    out.particles = particles_.size();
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
    clear_tree();
    long done = 0;
    max_tree_depth_ = 0;
    if (p_.root_halving && simulations > 0) {
      done = halving(simulations);
    } else for (;;) {
      if (simulations > 0 && done >= simulations) break;
      if (stop_.load(std::memory_order_relaxed) && done > 0) {
        out.stopped = true;
        break;
      }
      if (time_limit > 0 && (done & 15) == 0 &&
          seconds_since(start) >= time_limit && done > 0)
        break;
      State s = particles_[rng_.below(static_cast<uint32_t>(particles_.size()))];
      double feature = 0.0;
      simulate_v(s, 0, 0, feature);
      ++done;
    }
    stop_.store(false, std::memory_order_relaxed);
    last_simulations_ = done;
    out.action = halving_choice_ >= 0 ? halving_choice_ : greedy(0);
    halving_choice_ = -1;
    out.simulations = done;
    out.seconds = seconds_since(start);
    out.tree_nodes = vnodes_.size();
    out.max_tree_depth = max_tree_depth_;
    const VNode& root = vnodes_[0];
    for (int a = 0; a < num_actions_; ++a) {
      const QNode& q = qnodes_[root.first_q + static_cast<uint32_t>(a)];
      out.actions.push_back({a, q.visits, q.value});
    }
    out.relevance = relevance_;
    out.active_parts = active_parts_;
    return out.action;
  }

  // Move the belief to the child h·a·o, reinvigorate it, and clear the tree.
  // Returns false when no particle is left (the planner then acts at random).
  bool update(int action, uint64_t observation) {
    if (action < 0 || action >= num_actions_)
      throw std::invalid_argument("action: out of range");
    if (!particles_.empty()) anchor_ = particles_.front();
    std::vector<State> next;
    if (!vnodes_.empty()) {
      const uint32_t child = find_child(vnodes_[0].first_q + static_cast<uint32_t>(action), observation);
      if (child != kNone && vnodes_[child].particles != kNone)
        next = std::move(depth1_[vnodes_[child].particles]);
    }
    if (!particles_.empty()) {
      const long wanted = p_.transforms >= 0 ? p_.transforms : std::max(1L, last_simulations_ / 16);
      for (long i = 0; i < wanted; ++i) {
        for (int attempt = 0; attempt < p_.transform_attempts; ++attempt) {
          State s = particles_[rng_.below(static_cast<uint32_t>(particles_.size()))];
          d_.step(s, action, rng_);
          if (d_.local_move(s, action, observation, rng_)) {
            next.push_back(s);
            break;
          }
        }
      }
    }
    if constexpr (D::kHasShaping) {
      if (p_.ire) update_relevance();
    }
    particles_ = std::move(next);
    if (particles_.empty()) {
      // Without a belief, one state follows the real actions so that the random
      // fallback still knows the legal actions (a delivered box stays gone).
      out_of_particles_ = true;
      d_.step(anchor_, action, anchor_rng_);
      last_legal_ = d_.legal_actions(anchor_);
    }
    clear_tree();
    return !particles_.empty();
  }

  // Replace the root belief with these particles (sampled from a belief kept outside
  // the search, e.g. the exact one) and clear the tree.
  void set_particles(std::vector<State> particles) {
    particles_ = std::move(particles);
    out_of_particles_ = particles_.empty();
    clear_tree();
  }

  // Ask a running plan() (on another thread) to end after the simulation in progress;
  // plan() clears the request when it returns. The belief is never touched by plan().
  void stop() { stop_.store(true, std::memory_order_relaxed); }

  const std::vector<State>& particles() const { return particles_; }
  bool out_of_particles() const { return out_of_particles_; }
  const SearchParams& params() const { return p_; }
  const D& domain() const { return d_; }

 private:
  struct VNode {
    uint32_t visits = 0;
    uint32_t first_q = 0;
    uint32_t particles = kNone;  // index into depth1_ (depth-1 nodes only)
    uint64_t legal = ~0ull;      // actions the tree may take here (domain's legal set)
  };
  struct QNode {
    uint32_t visits = 0;
    uint32_t children = kNone;  // head of this action's observation edge list
    double value = 0.0;
  };
  struct Edge {
    uint64_t observation;
    uint32_t node;
    uint32_t next;
  };

  static double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }

  void clear_tree() {
    vnodes_.clear();
    qnodes_.clear();
    edges_.clear();
    for (auto& set : depth1_) set.clear();
    depth1_used_ = 0;
    const uint32_t root = new_vnode();
    if (!particles_.empty()) last_legal_ = vnodes_[root].legal = d_.legal_actions(particles_.front());
  }

  uint32_t new_vnode() {
    VNode v;
    v.first_q = static_cast<uint32_t>(qnodes_.size());
    qnodes_.resize(qnodes_.size() + static_cast<size_t>(num_actions_));
    vnodes_.push_back(v);
    return static_cast<uint32_t>(vnodes_.size() - 1);
  }

  uint32_t find_child(uint32_t q, uint64_t observation) const {
    for (uint32_t e = qnodes_[q].children; e != kNone; e = edges_[e].next)
      if (edges_[e].observation == observation) return edges_[e].node;
    return kNone;
  }

  // A new history node; its legal actions come from the state that reached it (in
  // both domains every state of one history has the same legal set).
  uint32_t expand(uint32_t q, uint64_t observation, const State& s) {
    const uint32_t node = new_vnode();
    vnodes_[node].legal = d_.legal_actions(s);
    edges_.push_back({observation, node, qnodes_[q].children});
    qnodes_[q].children = static_cast<uint32_t>(edges_.size() - 1);
    return node;
  }

  void add_sample(uint32_t v, const State& s) {
    if (vnodes_[v].particles == kNone) {
      if (depth1_used_ == depth1_.size()) depth1_.emplace_back();
      vnodes_[v].particles = static_cast<uint32_t>(depth1_used_++);
    }
    depth1_[vnodes_[v].particles].push_back(s);
  }

  bool allowed(int action, bool at_root) const {
    if constexpr (D::kHasShaping) {
      if (p_.ire && at_root) {
        const int part = D::bring_part(action);
        return part < 0 || ((active_parts_ >> part) & 1u);
      }
    }
    (void)action;
    (void)at_root;
    return true;
  }

  // The action of node v with the highest score(q) among those allowed here; ties
  // break uniformly at random (reservoir sampling, one pass).
  template <class Score>
  int best_action(uint32_t v, bool at_root, Score score) {
    const VNode& node = vnodes_[v];
    double best = -std::numeric_limits<double>::infinity();
    int choice = -1;
    uint32_t ties = 0;
    for (int a = 0; a < num_actions_; ++a) {
      if (!((node.legal >> a) & 1u) || !allowed(a, at_root)) continue;
      const double value = score(qnodes_[node.first_q + static_cast<uint32_t>(a)]);
      if (value > best) {
        best = value;
        choice = a;
        ties = 1;
      } else if (value == best && rng_.below(++ties) == 0) {
        choice = a;
      }
    }
    return choice;
  }

  // Sequential halving at the root (SearchParams::root_halving); returns the
  // simulations run and leaves the decision in halving_choice_.
  long halving(long simulations) {
    std::vector<int> alive;
    for (int a = 0; a < num_actions_; ++a)
      if (((vnodes_[0].legal >> a) & 1u) && allowed(a, true)) alive.push_back(a);
    if (alive.empty()) alive.push_back(0);
    int rounds = 0;
    for (size_t n = alive.size(); n > 1; n = (n + 1) / 2) ++rounds;
    long done = 0;
    rounds = std::max(rounds, 1);
    for (int round = 0; round < rounds; ++round) {
      // This round's budget, split evenly (the first actions take the remainder); the
      // last round spends everything left, so the search runs exactly `simulations`.
      const long budget = round == rounds - 1 ? simulations - done : (simulations - done) / (rounds - round);
      const auto n = static_cast<long>(alive.size());
      for (long i = 0; i < n; ++i) {
        const int a = alive[static_cast<size_t>(i)];
        const long share = budget / n + (i < budget % n ? 1 : 0);
        for (long k = 0; k < share && !stop_.load(std::memory_order_relaxed); ++k) {
          State s = particles_[rng_.below(static_cast<uint32_t>(particles_.size()))];
          double feature = 0.0;
          simulate_q(s, 0, a, 0, feature);
          ++vnodes_[0].visits;
          ++done;
        }
      }
      const uint32_t first = vnodes_[0].first_q;
      std::stable_sort(alive.begin(), alive.end(), [&](int x, int y) {
        return qnodes_[first + static_cast<uint32_t>(x)].value > qnodes_[first + static_cast<uint32_t>(y)].value;
      });
      if (alive.size() > 1) alive.resize((alive.size() + 1) / 2);
    }
    halving_choice_ = alive.front();
    return done;
  }

  // UCB1; an untried action scores +∞.
  int select_ucb(uint32_t v, bool at_root) {
    const uint32_t visits = vnodes_[v].visits;
    const double log_n = visits > 0 ? std::log(static_cast<double>(visits)) : 0.0;
    const double c = p_.exploration;
    return best_action(v, at_root, [log_n, c](const QNode& q) {
      return q.visits == 0 ? std::numeric_limits<double>::infinity()
                           : q.value + c * std::sqrt(log_n / q.visits);
    });
  }

  // The final choice: the best mean value (untried actions count as 0, the tree's prior).
  int greedy(uint32_t v) {
    const int a = best_action(v, true, [](const QNode& q) { return q.value; });
    return a < 0 ? 0 : a;
  }

  // One transition, with RAGE's shaping term added when enabled.
  StepResult shaped_step(State& s, int action) {
    if constexpr (D::kHasShaping) {
      if (p_.shaping) {
        const auto before = d_.probe(s);
        StepResult r = d_.step(s, action, rng_);
        r.reward += d_.shaping_weight() * d_.shaping_delta(before, s, action);
        return r;
      }
    }
    return d_.step(s, action, rng_);
  }

  double simulate_v(State& s, uint32_t v, int depth, double& feature) {
    if (depth >= p_.max_depth) return 0.0;
    max_tree_depth_ = std::max(max_tree_depth_, depth);
    if (depth == 1) add_sample(v, s);
    const int action = select_ucb(v, depth == 0);
    const double total = simulate_q(s, v, action, depth, feature);
    ++vnodes_[v].visits;
    if (p_.max_backup > 0 && depth > 0) {
      // The node's value is its best action's, not the mean of every explored return.
      double best = -std::numeric_limits<double>::infinity();
      const VNode& node = vnodes_[v];
      for (int a = 0; a < num_actions_; ++a) {
        const QNode& q = qnodes_[node.first_q + static_cast<uint32_t>(a)];
        if (q.visits >= static_cast<uint32_t>(p_.max_backup)) best = std::max(best, q.value);
      }
      if (best > -std::numeric_limits<double>::infinity()) return best;
    }
    return total;
  }

  double simulate_q(State& s, uint32_t v, int action, int depth, double& feature) {
    const StepResult r = shaped_step(s, action);
    const uint32_t q = vnodes_[v].first_q + static_cast<uint32_t>(action);
    uint32_t child = find_child(q, r.observation);
    if (child == kNone && !r.terminal && qnodes_[q].visits >= static_cast<uint32_t>(p_.expand_count))
      child = expand(q, r.observation, s);
    double delayed = 0.0, child_feature = 0.0;
    if (!r.terminal)
      delayed = child != kNone ? simulate_v(s, child, depth + 1, child_feature) : rollout(s, depth + 1);
    const double total = r.reward + d_.discount(action) * delayed;
    QNode& node = qnodes_[q];
    ++node.visits;
    node.value += (total - node.value) / node.visits;
    feature = r.reward + 0.5 * child_feature;
    if constexpr (D::kHasShaping) {
      if (p_.ire) record_feature(action, feature);
    }
    return total;
  }

  int rollout_action(const State& s) {
    if constexpr (D::kHasShaping) {
      if (p_.guided_rollouts) return d_.guided_action(s, rng_);
      if (p_.pgs_rollouts) return pgs_action(s);
    }
    int* out = buffer_.data();
    int count = d_.rollout_actions(s, out);
    if constexpr (D::kHasShaping) {
      if (p_.ire) {
        int kept = 0;
        for (int i = 0; i < count; ++i) {
          const int part = D::bring_part(out[i]);
          if (part < 0 || ((active_parts_ >> part) & 1u)) out[kept++] = out[i];
        }
        count = kept;
      }
    }
    return out[rng_.below(static_cast<uint32_t>(count))];
  }

  double rollout(State& s, int depth) {
    double total = 0.0, discount = 1.0;
    for (; depth < p_.max_depth; ++depth) {
      const int action = rollout_action(s);
      const StepResult r = shaped_step(s, action);
      total += discount * r.reward;
      discount *= d_.discount(action);
      if (r.terminal) break;
    }
    return total;
  }

  // RAGE's rollout policy is the domain's (spec §8: a one-step trial of each
  // candidate action, the best score wins): only the domain knows which parts of a
  // trial the candidates may share.
  int pgs_action(const State& s) {
    if constexpr (D::kHasShaping) {
      return d_.rollout_policy(s, p_.ire ? active_parts_ : d_.part_mask(), rng_);
    } else {
      (void)s;
      return 0;
    }
  }

  // --- IRE: relevance estimation of parts (spec §8, an option) ---
  void init_relevance() {
    relevance_.clear();
    features_.clear();
    active_parts_ = 0;
    if constexpr (D::kHasShaping) {
      active_parts_ = d_.part_mask();
      if (p_.ire) {
        features_.assign(static_cast<size_t>(d_.num_parts()), Feature{});
        relevance_.assign(static_cast<size_t>(d_.num_parts()), 0.0);
      }
    }
  }

  struct Feature {
    uint32_t count = 0;
    double mean = 0.0;
  };

  void record_feature(int action, double value) {
    const int part = D::bring_part(action);
    if (part < 0) return;
    Feature& f = features_[static_cast<size_t>(part)];
    ++f.count;
    f.mean += (value - f.mean) / f.count;
  }

  void update_relevance() {
    if constexpr (D::kHasShaping) {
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
  }

  const D& d_;
  SearchParams p_;
  Rng rng_;
  int num_actions_;
  std::vector<State> particles_;
  bool out_of_particles_ = false;
  long last_simulations_ = 1;
  std::vector<VNode> vnodes_;
  std::vector<QNode> qnodes_;
  std::vector<Edge> edges_;
  std::vector<std::vector<State>> depth1_;
  size_t depth1_used_ = 0;
  int max_tree_depth_ = 0;
  int halving_choice_ = -1;
  std::vector<int> buffer_;
  std::vector<Feature> features_;
  std::vector<double> relevance_;
  uint32_t active_parts_ = 0;
  std::atomic<bool> stop_{false};
  uint64_t last_legal_ = ~0ull;  // legal actions of the root, or of anchor_ without particles
  State anchor_{};               // the last belief's first particle, stepped on without one
  Rng anchor_rng_;
};

}  // namespace agr
