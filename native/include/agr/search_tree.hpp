// One POMCP search tree with its own random stream: the unit of parallel search.
//
// Pomcp<D> (pomcp.hpp) owns the belief and runs one SearchTree per thread from the
// same root particles (root parallelisation); the trees' root statistics are merged to
// choose the action. A tree never touches the belief: it reads the root particles and
// collects, at depth 1, the particles of the next belief.
//
// Memory: the tree lives in three flat arrays (value nodes, action nodes, observation
// edges) addressed by index and reused between decisions, so a search allocates
// nothing per simulation once the arrays have grown. Particles are kept only at depth
// 1. Between decisions the subtree of the action taken and the observation received
// may be kept (reroot): it becomes the new root with its visits and values.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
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
  bool ire = false;            // RAGE option: relevance estimation of action groups
  int transforms = -1;         // reinvigoration per update; -1: max(1, S/16)
  int transform_attempts = 1000;  // attempts per transform
  // Reinvigoration refills the next belief up to this many particles (0: the published
  // S/16 transforms only). A live run keeps one belief for hundreds of decisions, and at
  // small budgets the depth-1 particles of an unlikely observation can be a handful: a
  // RAGE run at 256 simulations ran out of particles after 500 decisions and acted at
  // random from then on (tests/app/nodes/test_long_run.py).
  int min_particles = 0;
  int threads = 1;             // search trees run in parallel (root parallelisation); 0: all cores
  bool reuse = false;          // keep the subtree of h·a·o between decisions (the robot's
                               // planners do; the published experiment's did not)
  // Root rule (beyond the paper): sequential halving over the root actions instead of
  // UCB1 when the budget is a simulation count. Every legal root action gets the same
  // share in the first round, the better half goes on, and so on; the last one left is
  // the decision. UCB1 lets the first-explored action grow a deep subtree whose value
  // outruns the others', which come from weaker rollouts. With several trees the
  // halving runs on the merged root statistics (see Pomcp::halving).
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

// A running mean of IRE's feature values F = r + 0.5·F_child for one action group.
struct Feature {
  uint32_t count = 0;
  double mean = 0.0;
  void add(double value) {
    ++count;
    mean += (value - mean) / count;
  }
  void merge(const Feature& other) {
    if (other.count == 0) return;
    const double total = static_cast<double>(count) + other.count;
    mean = (mean * count + other.mean * other.count) / total;
    count += other.count;
  }
};

// When a search must end: a simulation count, a wall-clock limit, a stop request.
struct SearchLimits {
  long simulations = 0;  // <= 0: no limit
  double time_limit = 0.0;  // seconds, <= 0: none
  std::chrono::steady_clock::time_point start;
  const std::atomic<bool>* stop = nullptr;
};

// Aligned to a cache line: the trees of one search sit next to each other in a vector
// and each thread writes its own tree's random stream and counters on every step, so
// neighbours must not share a line (false sharing between the search threads).
template <class D>
class alignas(64) SearchTree {
 public:
  using State = typename D::State;
  static constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

  struct QNode {
    uint32_t visits = 0;
    uint32_t children = kNone;  // head of this action's observation edge list
    double value = 0.0;
  };

  SearchTree(const D& domain, const SearchParams& params, uint64_t seed)
      : d_(&domain), p_(&params), rng_(seed), num_actions_(domain.num_actions()) {
    buffer_.resize(static_cast<size_t>(num_actions_));
  }

  // An empty tree whose root may take the actions of `root_legal`.
  void clear(uint64_t root_legal) {
    vnodes_.clear();
    qnodes_.clear();
    edges_.clear();
    recycle_depth1();
    vnodes_[new_vnode()].legal = root_legal;
  }

  // Keep the subtree below root·action·observation as the new root (its visits and
  // values; no particles, which the next search collects afresh). Without such a
  // child the tree is cleared. Returns the visits kept at the new root.
  uint32_t reroot(int action, uint64_t observation, uint64_t root_legal) {
    const uint32_t child =
        vnodes_.empty() ? kNone : find_child(vnodes_[0].first_q + static_cast<uint32_t>(action), observation);
    if (child == kNone) {
      clear(root_legal);
      return 0;
    }
    std::vector<VNode> vnodes;
    std::vector<QNode> qnodes;
    std::vector<Edge> edges;
    // Copy breadth-first: a node's new index is its position in `vnodes`.
    std::vector<uint32_t> order{child};
    vnodes.push_back(vnodes_[child]);
    for (size_t i = 0; i < order.size(); ++i) {
      const VNode& old = vnodes_[order[i]];
      vnodes[i].first_q = static_cast<uint32_t>(qnodes.size());
      vnodes[i].particles = kNone;
      for (int a = 0; a < num_actions_; ++a) {
        const QNode& q = qnodes_[old.first_q + static_cast<uint32_t>(a)];
        QNode copy{q.visits, kNone, q.value};
        for (uint32_t e = q.children; e != kNone; e = edges_[e].next) {
          order.push_back(edges_[e].node);
          vnodes.push_back(vnodes_[edges_[e].node]);
          edges.push_back({edges_[e].observation, static_cast<uint32_t>(vnodes.size() - 1), copy.children});
          copy.children = static_cast<uint32_t>(edges.size() - 1);
        }
        qnodes.push_back(copy);
      }
    }
    vnodes_ = std::move(vnodes);
    qnodes_ = std::move(qnodes);
    edges_ = std::move(edges);
    recycle_depth1();
    return vnodes_[0].visits;
  }

  // Run simulations from particles drawn uniformly from `particles` until a limit is
  // reached; `active_groups` are IRE's action groups the root and rollouts may use.
  // Returns the simulations run; `stopped` says whether a stop request ended it.
  long search(const std::vector<State>& particles, const SearchLimits& limits,
              uint32_t active_groups, bool& stopped) {
    active_groups_ = active_groups;
    stopped = false;
    long done = 0;
    max_depth_ = 0;
    const auto n = static_cast<uint32_t>(particles.size());
    uint32_t next = rng_.below(n);
    for (;;) {
      if (limits.simulations > 0 && done >= limits.simulations) break;
      if (limits.stop && limits.stop->load(std::memory_order_relaxed) && done > 0) {
        stopped = true;
        break;
      }
      if (limits.time_limit > 0 && (done & 15) == 0 && done > 0 &&
          seconds_since(limits.start) >= limits.time_limit)
        break;
      // The root particle of the next simulation is drawn now and prefetched: with
      // 2^18 particles the belief is far larger than the caches.
      const uint32_t index = next;
      next = rng_.below(n);
      prefetch(&particles[next]);
      State s = particles[index];
      double feature = 0.0;
      simulate_v(s, 0, 0, feature);
      ++done;
    }
    return done;
  }

  // Run `count` simulations that take `action` at the root (sequential halving's
  // rounds, Pomcp::halving), from particles drawn uniformly from `particles`, until
  // the count or another limit is reached. Returns the simulations run.
  long search_action(const std::vector<State>& particles, int action, long count,
                     const SearchLimits& limits, uint32_t active_groups, bool& stopped) {
    active_groups_ = active_groups;
    stopped = false;
    long done = 0;
    const auto n = static_cast<uint32_t>(particles.size());
    for (; done < count; ++done) {
      if (limits.stop && limits.stop->load(std::memory_order_relaxed)) {
        stopped = true;
        break;
      }
      if (limits.time_limit > 0 && (done & 15) == 0 && done > 0 &&
          seconds_since(limits.start) >= limits.time_limit)
        break;
      State s = particles[rng_.below(n)];
      double feature = 0.0;
      simulate_q(s, 0, action, 0, feature);
      ++vnodes_[0].visits;
    }
    return done;
  }

  // Reset the deepest depth seen (once per plan, before its first search call).
  void start_plan() { max_depth_ = 0; }

  const QNode& root_action(int action) const { return qnodes_[vnodes_[0].first_q + static_cast<uint32_t>(action)]; }
  uint32_t root_visits() const { return vnodes_[0].visits; }
  uint64_t root_legal() const { return vnodes_[0].legal; }
  size_t nodes() const { return vnodes_.size(); }
  // States the depth-1 particle sets can hold without allocating (their storage).
  size_t particle_capacity() const {
    size_t total = 0;
    for (const auto& set : depth1_) total += set.capacity();
    return total;
  }
  int max_depth() const { return max_depth_; }
  Rng& rng() { return rng_; }

  // Move the particles collected at root·action·observation to the end of `out`.
  void take_particles(int action, uint64_t observation, std::vector<State>& out) {
    if (vnodes_.empty()) return;
    const uint32_t child = find_child(vnodes_[0].first_q + static_cast<uint32_t>(action), observation);
    if (child == kNone || vnodes_[child].particles == kNone) return;
    auto& set = depth1_[vnodes_[child].particles];
    if (out.empty()) {
      out.swap(set);
    } else {
      out.insert(out.end(), set.begin(), set.end());
    }
    set.clear();
  }

  // IRE's feature values of this tree's last search, by action group (then cleared).
  std::vector<Feature>& features() { return features_; }

 private:
  struct VNode {
    uint32_t visits = 0;
    uint32_t first_q = 0;
    uint32_t particles = kNone;  // index into depth1_ (depth-1 nodes only)
    uint64_t legal = ~0ull;      // actions the tree may take here (domain's legal set)
  };
  struct Edge {
    uint64_t observation;
    uint32_t node;
    uint32_t next;
  };

  static double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  }

  static void prefetch(const State* s) {
    const char* p = reinterpret_cast<const char*>(s);
    for (size_t off = 0; off < sizeof(State); off += 64) __builtin_prefetch(p + off);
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
    vnodes_[node].legal = d_->legal_actions(s);
    edges_.push_back({observation, node, qnodes_[q].children});
    qnodes_[q].children = static_cast<uint32_t>(edges_.size() - 1);
    return node;
  }

  // Empty the depth-1 particle sets for the next search, keeping a set's storage only
  // up to about twice what the last search put in it. Why: a slot goes to whichever
  // node first takes a particle, so without this every slot kept the largest capacity
  // it ever held, and over an episode the search's memory only grew (bayes-rage: +15 MB
  // a decision at 65 536 simulations; 15 GB over a real run at 262 144).
  void recycle_depth1() {
    for (auto& set : depth1_) {
      const size_t used = set.size();
      set.clear();
      if (set.capacity() > 2 * used + 64) std::vector<State>().swap(set);
    }
    depth1_used_ = 0;
  }

  void add_sample(uint32_t v, const State& s) {
    if (vnodes_[v].particles == kNone) {
      if (depth1_used_ == depth1_.size()) depth1_.emplace_back();
      vnodes_[v].particles = static_cast<uint32_t>(depth1_used_++);
    }
    depth1_[vnodes_[v].particles].push_back(s);
  }

  bool group_active(int action) const {
    const int group = D::action_group(action);
    return group < 0 || ((active_groups_ >> group) & 1u);
  }

  // UCB1 over the node's legal actions (IRE: at the root only active groups); an
  // untried action scores +∞; ties break uniformly at random (reservoir sampling).
  int select_ucb(uint32_t v, bool at_root) {
    const VNode& node = vnodes_[v];
    const double log_n = node.visits > 0 ? std::log(static_cast<double>(node.visits)) : 0.0;
    const double c = p_->exploration;
    const bool filter = p_->ire && at_root;
    double best = -std::numeric_limits<double>::infinity();
    int choice = -1;
    uint32_t ties = 0;
    for (int a = 0; a < num_actions_; ++a) {
      if (!((node.legal >> a) & 1u) || (filter && !group_active(a))) continue;
      const QNode& q = qnodes_[node.first_q + static_cast<uint32_t>(a)];
      const double value = q.visits == 0 ? std::numeric_limits<double>::infinity()
                                         : q.value + c * std::sqrt(log_n / q.visits);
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

  // One transition, with RAGE's shaping term added when enabled.
  StepResult shaped_step(State& s, int action) {
    if constexpr (D::kHasShaping) {
      if (p_->shaping) {
        const auto before = d_->probe(s);
        StepResult r = d_->step(s, action, rng_);
        r.reward += d_->shaping_weight() * d_->shaping_delta(before, s, action);
        return r;
      }
    }
    return d_->step(s, action, rng_);
  }

  double simulate_v(State& s, uint32_t v, int depth, double& feature) {
    if (depth >= p_->max_depth) return 0.0;
    max_depth_ = std::max(max_depth_, depth);
    if (depth == 1) add_sample(v, s);
    const int action = select_ucb(v, depth == 0);
    const double total = simulate_q(s, v, action, depth, feature);
    ++vnodes_[v].visits;
    if (p_->max_backup > 0 && depth > 0) {
      // The node's value is its best action's, not the mean of every explored return.
      double best = -std::numeric_limits<double>::infinity();
      const VNode& node = vnodes_[v];
      for (int a = 0; a < num_actions_; ++a) {
        const QNode& q = qnodes_[node.first_q + static_cast<uint32_t>(a)];
        if (q.visits >= static_cast<uint32_t>(p_->max_backup)) best = std::max(best, q.value);
      }
      if (best > -std::numeric_limits<double>::infinity()) return best;
    }
    return total;
  }

  double simulate_q(State& s, uint32_t v, int action, int depth, double& feature) {
    const StepResult r = shaped_step(s, action);
    const uint32_t q = vnodes_[v].first_q + static_cast<uint32_t>(action);
    uint32_t child = find_child(q, r.observation);
    if (child == kNone && !r.terminal && qnodes_[q].visits >= static_cast<uint32_t>(p_->expand_count))
      child = expand(q, r.observation, s);
    double delayed = 0.0, child_feature = 0.0;
    if (!r.terminal)
      delayed = child != kNone ? simulate_v(s, child, depth + 1, child_feature) : rollout(s, depth + 1);
    const double total = r.reward + d_->discount(action) * delayed;
    QNode& node = qnodes_[q];
    ++node.visits;
    node.value += (total - node.value) / node.visits;
    feature = r.reward + 0.5 * child_feature;
    if (p_->ire) {
      const int group = D::action_group(action);
      if (group >= 0) {
        if (features_.size() <= static_cast<size_t>(group)) features_.resize(static_cast<size_t>(group) + 1);
        features_[static_cast<size_t>(group)].add(feature);
      }
    }
    return total;
  }

  int rollout_action(const State& s) {
    if constexpr (D::kHasShaping) {
      if (p_->guided_rollouts) return d_->guided_action(s, rng_);
      if (p_->pgs_rollouts) return d_->rollout_policy(s, p_->ire ? active_groups_ : d_->all_groups(), rng_);
    }
    int* out = buffer_.data();
    int count = d_->rollout_actions(s, out);
    if (p_->ire) {
      int kept = 0;
      for (int i = 0; i < count; ++i)
        if (group_active(out[i])) out[kept++] = out[i];
      count = kept;
    }
    return out[rng_.below(static_cast<uint32_t>(count))];
  }

  double rollout(State& s, int depth) {
    double total = 0.0, discount = 1.0;
    for (; depth < p_->max_depth; ++depth) {
      if constexpr (D::kHasShaping) {
        // The domain's dead end (nothing can finish the task): its tail in closed form.
        if (d_->dead_end(s)) {
          total += discount * d_->dead_end_return(s, p_->max_depth - depth, p_->shaping, rng_);
          break;
        }
        // RAGE's rollout policy stalled: it can only look on (rule stalled_rollouts).
        if (p_->pgs_rollouts && !p_->guided_rollouts && d_->stalled(s)) {
          total += discount * d_->stalled_return(s, p_->max_depth - depth, p_->shaping, rng_);
          break;
        }
      }
      const int action = rollout_action(s);
      const StepResult r = shaped_step(s, action);
      total += discount * r.reward;
      discount *= d_->discount(action);
      if (r.terminal) break;
    }
    return total;
  }

  const D* d_;
  const SearchParams* p_;
  Rng rng_;
  int num_actions_;
  std::vector<VNode> vnodes_;
  std::vector<QNode> qnodes_;
  std::vector<Edge> edges_;
  std::vector<std::vector<State>> depth1_;
  size_t depth1_used_ = 0;
  int max_depth_ = 0;
  uint32_t active_groups_ = ~0u;
  std::vector<int> buffer_;
  std::vector<Feature> features_;
};

}  // namespace agr
