// The exact belief of the AGR model (see exact_belief.hpp for why and when).
//
// The transition below enumerates what AgrModel::step samples, branch by branch:
// worker_decision (timed model) and worker_step (published chain), the draw of the
// worker's next part in closed form (up to m + 1 draws with replacement from a type of
// m parts of which u are not mounted: none with probability q^(m+1), q = (m − u)/m,
// each free part with (1 − q^(m+1))/u), and the delivery. tests/native/test_exact_belief.py
// checks it against sampled steps of the model and against an independent enumeration,
// and the lazy inventory bits (resolve, weigh_inventory) against the eager enumeration.
#include "agr/exact_belief.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <stdexcept>

namespace agr {
namespace {

constexpr uint32_t bit(int p) { return 1u << p; }
constexpr uint8_t kNoObject = 31;  // packed "no object"

}  // namespace

bool ExactBelief::supported(const AgrModel& model) {
  // The packed world: 16 bits per part set, 3 bits of type. The support itself is
  // bounded by max_states, not by the joint space.
  return model.num_parts() <= 16 && model.num_types() <= 8;
}

ExactBelief::ExactBelief(const AgrModel& model, size_t max_states, double floor, bool lazy_inventory)
    : m_(model), max_states_(max_states), floor_(floor), lazy_(lazy_inventory) {
  if (model.num_parts() > 16)
    throw std::invalid_argument("exact belief: at most 16 parts (the packed hidden state)");
  if (model.num_types() > 8)
    throw std::invalid_argument("exact belief: at most 8 types (the packed hidden state)");
  if (max_states_ < 1) throw std::invalid_argument("exact belief: max_states must be at least 1");
  const Timing& tm = m_.description().timing;
  timed_ = tm.pace > 0.0;
  if (timed_) {
    const double seconds[4] = {tm.perceive, tm.inspect_type, tm.inspect_inventory, tm.bring};
    for (int i = 0; i < 4; ++i) {
      const double x = seconds[i] / tm.pace;  // as AgrModel computes it
      decisions_whole_[i] = static_cast<int>(std::floor(x));
      decisions_frac_[i] = x - std::floor(x);
    }
  }
  reset();
}

ExactBelief::Key ExactBelief::pack(const HiddenWorld& h) const {
  // An unknown bit is stored as 0, so that equal worlds have equal keys.
  const uint32_t known = h.known & m_.part_mask();
  const uint64_t object = h.object == kNoPart ? kNoObject : h.object;
  Key k;
  k.lo = static_cast<uint64_t>(h.assembled & 0xFFFFu) | (static_cast<uint64_t>(h.available & known & 0xFFFFu) << 16) |
         (static_cast<uint64_t>(h.needed & 0xFFFFu) << 32) | (static_cast<uint64_t>(h.type & 7u) << 48) |
         (static_cast<uint64_t>(h.activity) << 51) | (static_cast<uint64_t>(h.result) << 53) |
         (static_cast<uint64_t>(h.complete) << 55) | (object << 56);
  k.hi = known | (static_cast<uint64_t>(h.flip & known) << 32);
  return k;
}

HiddenWorld ExactBelief::unpack(const Key& k) const {
  const uint64_t key = k.lo;
  HiddenWorld h;
  h.known = static_cast<uint32_t>(k.hi & 0xFFFFFFFFu);
  h.flip = static_cast<uint32_t>(k.hi >> 32);
  h.assembled = static_cast<uint32_t>(key & 0xFFFFu);
  h.available = static_cast<uint32_t>((key >> 16) & 0xFFFFu);
  h.needed = static_cast<uint32_t>((key >> 32) & 0xFFFFu);
  h.type = static_cast<uint8_t>((key >> 48) & 7u);
  h.activity = static_cast<Activity>((key >> 51) & 3u);
  h.result = static_cast<WorkerResult>((key >> 53) & 3u);
  h.complete = ((key >> 55) & 1u) != 0;
  const auto object = static_cast<uint8_t>((key >> 56) & 31u);
  h.object = object == kNoObject ? kNoPart : object;
  return h;
}

AgrState ExactBelief::compose(const HiddenWorld& h) const {
  AgrState s = base_;
  s.assembled = h.assembled;
  s.available = h.available;
  s.needed = h.needed;
  s.type = h.type;
  s.activity = h.activity;
  s.object = h.object;
  s.result = h.result;
  s.complete = h.complete;
  return s;
}

void ExactBelief::reset() {
  Rng rng(0);
  m_.sample_initial(base_, rng);  // the estimates at their start; the hidden facts are ours
  const int n = m_.num_parts(), k = m_.num_types();
  keys_.clear();
  probs_.clear();
  if (lazy_) {
    // Each type with every inventory bit an unresolved fair coin.
    for (int t = 0; t < k; ++t) {
      HiddenWorld h;
      h.type = static_cast<uint8_t>(t);
      h.known = 0;
      keys_.push_back(pack(h));
      probs_.push_back(1.0 / k);
    }
  } else {
    const double p = 1.0 / (static_cast<double>(k) * std::ldexp(1.0, n));
    for (int t = 0; t < k; ++t) {
      for (uint32_t available = 0; available < (1u << n); ++available) {
        HiddenWorld h;
        h.type = static_cast<uint8_t>(t);
        h.available = available;
        h.known = m_.part_mask();
        keys_.push_back(pack(h));
        probs_.push_back(p);
      }
    }
  }
  std::sort(keys_.begin(), keys_.end());  // all equal probabilities: the order of update()
  stats_ = ExactBeliefStats{};
  stats_.states = stats_.peak_states = keys_.size();
  rebuild_cumulative();
  stats_.peak_bytes = bytes();
}

double ExactBelief::bits_likelihood(int wrong, bool robust) const {
  // AgrModel::observation_likelihood of a bit vector `wrong` bits away from the
  // observation; robust: the fallback's one factor per wrong bit beyond one.
  const double a = m_.description().accuracy;
  const double one = (1.0 - a) / m_.num_parts();
  if (wrong == 0) return a;
  if (wrong == 1) return one;
  return robust ? std::pow(std::max(one, 1e-6), wrong) : 0.0;
}

template <class F>
void ExactBelief::resolve(const HiddenWorld& h, double p, int part, F&& f) const {
  const uint32_t b = bit(part);
  if (h.flip & b) {
    // One bit of the flip set is wrong: this one with probability 1/|flip|.
    const int n = __builtin_popcount(h.flip);
    HiddenWorld wrong = h, right = h;
    wrong.available ^= b;
    wrong.flip = 0;
    right.flip &= ~b;
    if (n == 2) {  // then the other one is wrong for sure
      right.available ^= right.flip;
      right.flip = 0;
    }
    f(wrong, p / n);
    f(right, p * (n - 1) / n);
    return;
  }
  if (h.known & b) {
    f(h, p);
    return;
  }
  // An untouched bit is a fair coin whatever else is known (see the header).
  HiddenWorld one = h, zero = h;
  one.known |= b;
  one.available |= b;
  zero.known |= b;
  zero.available &= ~b;
  f(one, 0.5 * p);
  f(zero, 0.5 * p);
}

template <class Emit>
void ExactBelief::weigh_inventory(const HiddenWorld& h, double p, uint64_t observation, Emit& emit) const {
  // The likelihood of the observation o given a full vector v depends on the number of
  // bits where they differ (bits_likelihood). The world stands for several vectors:
  const uint32_t all = m_.part_mask();
  const uint32_t o = m_.decode(observation) & all;
  const uint32_t unknown = ~h.known & all;
  if (h.flip) {
    // (a) The stored bits with one bit of `flip` wrong, each 1/|flip| (a world an earlier
    // look left; every bit is known then). With d the stored bits that differ from o,
    // flipping j ∈ d leaves |d| − 1 wrong bits (a fully known world each), flipping
    // j ∉ d makes |d| + 1, the same for every such j: one world with the flip set
    // flip \ d. Exact for the robust likelihood too.
    if (unknown) throw std::logic_error("exact belief: a flip set with unknown bits");
    const uint32_t d = (o ^ h.available) & all;
    const int wrong = __builtin_popcount(d), n = __builtin_popcount(h.flip);
    for (uint32_t m = h.flip & d; m; m &= m - 1) {
      const double q = p / n * bits_likelihood(wrong - 1, robust_);
      if (!(q > 0.0)) break;
      HiddenWorld v = h;
      v.available ^= m & (~m + 1);
      v.flip = 0;
      emit(v, q);
    }
    const uint32_t rest = h.flip & ~d;
    const int r = __builtin_popcount(rest);
    const double q = p * r / n * bits_likelihood(wrong + 1, robust_);
    if (r > 0 && q > 0.0) {
      HiddenWorld v = h;
      v.flip = rest;
      if (r == 1) {
        v.available ^= rest;
        v.flip = 0;
      }
      emit(v, q);
    }
    return;
  }
  // (b) The completions of the unknown bits, each of prior 2^-u: `base` wrong bits among
  // the known ones, plus those among the unknown. The completion agreeing with o on
  // the unknown bits is one world; the u completions with one unknown bit wrong all
  // weigh the same and make one world whose flip set is the unknown bits; the exact
  // likelihood is 0 beyond, and the robust fallback's weight there is added to cut_
  // (pruned mass). With every bit known this is the eager likelihood.
  const int u = __builtin_popcount(unknown);
  const int base = __builtin_popcount((o ^ h.available) & h.known & all);
  const double prior = p * std::ldexp(1.0, -u);
  HiddenWorld v = h;
  v.known = all;
  v.available = (h.available & h.known) | (o & unknown);
  const double same = prior * bits_likelihood(base, robust_);
  if (same > 0.0) emit(v, same);
  if (u == 0) return;
  const double flipped = prior * u * bits_likelihood(base + 1, robust_);
  if (flipped > 0.0) {
    HiddenWorld w = v;
    if (u == 1) {
      w.available ^= unknown;
    } else {
      w.flip = unknown;
    }
    emit(w, flipped);
  }
  if (!robust_) return;
  double choose = static_cast<double>(u) * (u - 1) / 2.0;  // C(u, k) from k = 2
  for (int k = 2; k <= u; ++k) {
    cut_ += prior * choose * bits_likelihood(base + k, true);
    choose = choose * (u - k) / (k + 1);
  }
}

double ExactBelief::likelihood(const HiddenWorld& h, int action, uint64_t observation, bool robust) const {
  // Every action but INSPECT_INVENTORY (weigh_inventory): they read no inventory bit.
  AgrState s;
  s.assembled = h.assembled;
  s.available = h.available;
  s.type = h.type;
  const double exact = m_.observation_likelihood(s, action, observation);
  if (!robust || exact > 0.0) return exact;
  // Outside the model: one factor per wrong bit (or a wrong type answer).
  const double a = m_.description().accuracy;
  if (action == kInspectType) return std::max((1.0 - a) / std::max(1, m_.num_types() - 1), 1e-6);
  const uint32_t truth = action == kPerceive ? h.assembled : h.available;
  const int wrong = __builtin_popcount((m_.decode(observation) ^ truth) & m_.part_mask());
  return std::pow(std::max((1.0 - a) / m_.num_parts(), 1e-6), wrong);
}

template <class Emit>
void ExactBelief::draw(const HiddenWorld& h, double p, Emit& emit, bool timed) const {
  // The worker reaches for a part (AgrModel::draw_part) and, in the timed chain, tries
  // to mount it at once; in the published chain the attempt is the step's outcome.
  const int k = m_.num_types();
  const double e = m_.description().expertise;
  for (int t = 0; t < k; ++t) {
    const double pt = p * (t == h.type ? e : (1.0 - e) / (k - 1));
    if (pt <= 0.0) continue;
    const auto& parts = m_.description().types[static_cast<size_t>(t)];
    const auto size = static_cast<double>(parts.size());
    int free = 0;
    for (int part : parts) free += !(h.assembled & bit(part));
    const double none = std::pow((size - free) / size, size + 1.0);
    if (none > 0.0) {
      HiddenWorld n = h;  // every draw hit a mounted part: idle
      emit(n, pt * none);
    }
    if (free == 0) continue;
    const double each = pt * (1.0 - none) / free;
    for (int part : parts) {
      if (h.assembled & bit(part)) continue;
      HiddenWorld n = h;
      const uint32_t b = bit(part);
      n.object = static_cast<uint8_t>(part);
      if (!timed) {
        n.activity = Activity::Assemble;  // the attempt is the next step's outcome
        emit(n, each);
        continue;
      }
      // The mount attempt reads the part's inventory bit.
      resolve(n, each, part, [&](HiddenWorld m, double q) {
        if (m.available & b) {
          m.available &= ~b;
          m.assembled |= b;
          m.activity = Activity::Assemble;
        } else {
          m.activity = Activity::Wait;
          m.result = WorkerResult::Fail;
          m.needed |= b;
        }
        emit(m, q);
      });
    }
  }
}

template <class Emit>
void ExactBelief::worker_decision(const HiddenWorld& h, double p, Emit& emit) const {
  // AgrModel::worker_decision, branch by branch.
  if (h.activity == Activity::Wait && h.object != kNoPart &&
      (!(h.known & bit(h.object)) || (h.flip & bit(h.object)))) {
    // Whether the part arrived reads its bit (known in every world this class makes:
    // a wait follows a failed attempt; kept general for transition()'s callers).
    resolve(h, p, h.object, [&](const HiddenWorld& m, double q) { worker_decision(m, q, emit); });
    return;
  }
  const double e = m_.description().expertise, pause = m_.description().pause;
  const uint32_t required = m_.type_mask(h.type);
  const uint32_t wrong = h.assembled & ~required;
  const bool arrived = h.activity == Activity::Wait && (h.available & bit(h.object));
  HiddenWorld n = h;
  n.result = WorkerResult::Ok;
  if (!arrived && (h.assembled & required) == required && wrong == 0) {
    n.complete = true;
    n.activity = Activity::None;
    n.object = kNoPart;
    n.result = WorkerResult::Done;
    emit(n, p);
    return;
  }
  if (!arrived && wrong) {
    const int part = __builtin_ctz(wrong);
    HiddenWorld r = n;
    r.assembled &= ~bit(part);
    r.activity = Activity::Remove;
    r.object = static_cast<uint8_t>(part);
    // The removed part goes to hand: its bit is written (resolved first, so that a flip
    // set keeps its meaning; an unknown bit's two halves merge again).
    if (e > 0.0)
      resolve(r, p * e, part, [&](HiddenWorld m, double q) {
        m.available |= bit(part);
        emit(m, q);
      });
    p *= 1.0 - e;
    if (p <= 0.0) return;
  }
  n.activity = Activity::None;
  n.object = kNoPart;
  if (arrived) {
    const uint32_t b = bit(h.object);
    n.object = h.object;
    n.available &= ~b;
    n.assembled |= b;
    n.activity = Activity::Assemble;
    emit(n, p);
    return;
  }
  if (pause > 0.0) emit(n, p * pause);
  if (pause < 1.0) draw(n, p * (1.0 - pause), emit, true);
}

template <class Emit>
void ExactBelief::worker_step(const HiddenWorld& h, double p, Emit& emit) const {
  // AgrModel::worker_step and the `needed` flag of AgrModel::step, branch by branch.
  auto outcome = [&](HiddenWorld n, double q) {
    n.result = WorkerResult::Ok;
    if (n.activity == Activity::None && n.complete) {
      n.result = WorkerResult::Done;
    } else if (n.activity == Activity::Assemble) {
      const uint32_t b = bit(n.object);
      // The attempt reads the part's inventory bit.
      resolve(n, q, n.object, [&](HiddenWorld m, double r) {
        if (m.available & b) {
          m.available &= ~b;
          m.assembled |= b;
        } else {
          m.result = WorkerResult::Fail;
          m.needed |= b;
        }
        emit(m, r);
      });
      return;
    } else if (n.activity == Activity::Remove) {
      const uint32_t b = bit(n.object);
      if (n.assembled & b) {
        n.assembled &= ~b;
        resolve(n, q, n.object, [&](HiddenWorld m, double r) {
          m.available |= b;
          emit(m, r);
        });
        return;
      }
      n.result = WorkerResult::Fail;
    }
    emit(n, q);
  };
  const double e = m_.description().expertise, pause = m_.description().pause;
  HiddenWorld n = h;
  const uint32_t required = m_.type_mask(h.type);
  const uint32_t wrong = h.assembled & ~required;
  if ((h.assembled & required) == required && wrong == 0) {
    n.complete = true;
    n.activity = Activity::None;
    n.object = kNoPart;
    outcome(n, p);
  } else if (h.activity == Activity::None) {
    if (wrong) {
      HiddenWorld r = n;
      r.activity = Activity::Remove;
      r.object = static_cast<uint8_t>(__builtin_ctz(wrong));
      if (e > 0.0) outcome(r, p * e);
      p *= 1.0 - e;
      if (p <= 0.0) return;
    }
    n.object = kNoPart;
    if (pause > 0.0) outcome(n, p * pause);
    if (pause < 1.0) draw(n, p * (1.0 - pause), outcome, false);
  } else if (h.activity == Activity::Assemble) {
    n.activity = h.result == WorkerResult::Ok ? Activity::None : Activity::Wait;
    outcome(n, p);
  } else {
    n.activity = Activity::None;
    outcome(n, p);
  }
}

ExactBelief::Distribution ExactBelief::propagate(const Distribution& in, int action, uint64_t observation,
                                                bool weigh) const {
  // A complete world's step is terminal: the real step was not, so it has no
  // successor. Timed: a perception sees the world before the worker moves, and a
  // delivery arrives after the worker's decisions during the trip
  // (AgrModel::timed_step); the decisions are applied one at a time to the whole
  // distribution, merging equal worlds in between. Published: the robot's effect,
  // then one worker step.
  const int part = AgrModel::bring_part(action);
  const double success = m_.description().bring_success;
  Distribution cur;
  cur.reserve(in.size());
  size_t work = 0;  // the largest map of this step, for stats().peak_bytes
  auto account = [&](const Distribution& d) { work = std::max(work, map_bytes(d)); };
  // A map that outgrows twice the cap is cut back to the cap at once (the smallest
  // weights dropped into cut_), so that a step's memory and time stay bounded; it
  // never happens below the cap, where the step is exact.
  auto grown = [&](Distribution& d) {
    if (d.size() > 2 * max_states_) {
      account(d);
      trim(d);
    }
  };
  if (weigh && action == kInspectInventory) {
    auto emit = [&](const HiddenWorld& n, double q) {
      cur[pack(n)] += q;
      grown(cur);
    };
    for (const auto& [key, p] : in) {
      const HiddenWorld h = unpack(key);
      if (!h.complete) weigh_inventory(h, p, observation, emit);
    }
  } else {
    for (const auto& [key, p] : in) {
      const HiddenWorld h = unpack(key);
      if (h.complete) continue;
      const double w = (part < 0 && weigh) ? p * likelihood(h, action, observation, robust_) : p;
      if (w > 0.0) cur[key] += w;
    }
  }
  account(cur);
  const double lost = m_.description().bring_lost;
  auto delivered = [&](const Distribution& d) {
    // AgrModel::bring: the box lost on the way (kBringLost, nothing changes in the
    // world), else delivered with probability bring_success, else failed.
    if (part < 0) return d;
    Distribution out;
    out.reserve(d.size());
    const double kept = 1.0 - lost;
    for (const auto& [key, p] : d) {
      const HiddenWorld h = unpack(key);
      if (kept * success > 0.0 && (!weigh || observation == kBringDelivered)) {
        resolve(h, p * kept * success, part, [&](HiddenWorld got, double q) {
          got.available |= bit(part);
          got.needed &= ~bit(part);
          out[pack(got)] += q;
        });
      }
      if (kept * (1.0 - success) > 0.0 && (!weigh || observation == kBringFailed))
        out[pack(h)] += p * kept * (1.0 - success);
      if (lost > 0.0 && (!weigh || observation == kBringLost)) out[pack(h)] += p * lost;
    }
    // The weight cut earlier would have met the same factor (it is the same in every world).
    double factor = 0.0;
    if (!weigh || observation == kBringDelivered) factor += kept * success;
    if (!weigh || observation == kBringFailed) factor += kept * (1.0 - success);
    if (!weigh || observation == kBringLost) factor += lost;
    cut_ *= factor;
    account(out);
    grown(out);
    return out;
  };
  if (!timed_) {
    const Distribution robot = delivered(cur);
    Distribution out;
    out.reserve(robot.size());
    auto emit = [&](const HiddenWorld& n, double q) {
      if (!(q > 0.0)) return;
      out[pack(n)] += q;
      grown(out);
    };
    for (const auto& [key, p] : robot) worker_step(unpack(key), p, emit);
    account(out);
    work_bytes_ = std::max(work_bytes_, work);
    return out;
  }
  auto decide = [&](const Distribution& d) {
    Distribution out;
    out.reserve(d.size());
    auto emit = [&](HiddenWorld n, double q) {
      if (!(q > 0.0)) return;
      // Only a waiting worker's object matters to the timed chain's future.
      if (n.activity != Activity::Wait) {
        n.activity = Activity::None;
        n.object = kNoPart;
        n.result = n.complete ? WorkerResult::Done : WorkerResult::Ok;
      }
      out[pack(n)] += q;
      grown(out);
    };
    for (const auto& [key, p] : d) {
      const HiddenWorld h = unpack(key);
      if (h.complete) {
        emit(h, p);  // the chain stops at completion
      } else {
        worker_decision(h, p, emit);
      }
    }
    account(out);
    return out;
  };
  const auto kind = static_cast<size_t>(std::min(action, static_cast<int>(kFirstBring)));
  const double frac = decisions_frac_[kind];
  for (int i = 0; i < decisions_whole_[kind]; ++i) cur = decide(cur);
  if (frac > 0.0) {
    const double before = cut_;
    Distribution more = decide(cur);
    cut_ = before + frac * (cut_ - before);  // what `more` lost weighs frac in the mixture
    for (auto& kv : cur) kv.second *= 1.0 - frac;
    for (const auto& [key, p] : more) cur[key] += p * frac;
    account(cur);
    grown(cur);
  }
  Distribution out = delivered(cur);
  work_bytes_ = std::max(work_bytes_, work);
  return out;
}

void ExactBelief::trim(Distribution& d) const {
  // Keep the max_states_ largest weights (ties at the threshold in the map's order).
  if (d.size() <= max_states_) return;
  std::vector<double> w;
  w.reserve(d.size());
  for (const auto& kv : d) w.push_back(kv.second);
  const auto nth = w.begin() + static_cast<long>(max_states_ - 1);
  std::nth_element(w.begin(), nth, w.end(), std::greater<double>());
  const double threshold = *nth;
  size_t above = 0;
  for (double x : w) above += x > threshold;
  size_t ties = max_states_ - above;  // entries equal to the threshold that stay
  std::vector<Distribution::Entry> kept;
  kept.reserve(max_states_);
  for (const auto& kv : d) {
    if (kv.second > threshold || (kv.second == threshold && ties > 0 && ties-- > 0)) {
      kept.push_back(kv);
    } else {
      cut_ += kv.second;
    }
  }
  d.clear();
  d.reserve(kept.size());
  for (const auto& kv : kept) d[kv.first] = kv.second;
}

size_t ExactBelief::map_bytes(const Distribution& d) const {
  return d.capacity() * sizeof(Distribution::Entry);
}

void ExactBelief::transition(const HiddenWorld& world, int action, uint64_t observation, bool weigh,
                             std::vector<std::pair<HiddenWorld, double>>& out) const {
  if (action < 0 || action >= m_.num_actions()) throw std::invalid_argument("action: out of range");
  out.clear();
  Distribution in;
  in[pack(world)] = 1.0;
  const Distribution next = propagate(in, action, observation, weigh);
  std::vector<Key> keys;
  for (const auto& kv : next)
    if (kv.second > 0.0) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());
  for (const Key& k : keys) out.emplace_back(unpack(k), next.find(k)->second);
}

bool ExactBelief::update(int action, uint64_t observation) { return advance(action, observation, true); }

bool ExactBelief::elapse(int action) {
  if (action < 0 || action >= kFirstBring) throw std::invalid_argument("elapse: only a look can go unobserved");
  return advance(action, 0, false);
}

bool ExactBelief::advance(int action, uint64_t observation, bool observed) {
  if (action < 0 || action >= m_.num_actions()) throw std::invalid_argument("action: out of range");
  ++stats_.updates;
  Distribution in;
  in.reserve(keys_.size());
  for (size_t i = 0; i < keys_.size(); ++i) in[keys_[i]] = probs_[i];
  work_bytes_ = map_bytes(in);
  double cut = 0.0;  // the weight propagate left out (unnormalised, as the result's)
  auto run = [&](bool robust) {
    robust_ = robust;
    cut_ = 0.0;
    Distribution out = propagate(in, action, observation, observed);
    robust_ = false;
    cut = cut_;
    return out;
  };
  auto mass = [](const Distribution& d) {
    double total = 0.0;
    for (const auto& kv : d) total += kv.second;
    return total;
  };
  Distribution next = run(false);
  double total = mass(next) + cut;
  const bool explained = total > 0.0;
  if (!explained && observed) {
    ++stats_.unexplained;
    next = run(true);
    total = mass(next) + cut;
  }
  // The common estimates follow the real observation (as AgrModel::step applies it);
  // a look that observed nothing leaves them as they were.
  const int part = AgrModel::bring_part(action);
  if (observed) {
    if (action == kPerceive) m_.update_assembled(base_, observation);
    if (action == kInspectInventory) m_.update_inventory(base_, observation);
    if (action == kInspectType) m_.update_type(base_, observation);
    if (part >= 0 && observation == kBringDelivered) m_.deliver(base_, part);
    if (part >= 0 && observation == kBringLost) base_.stocked &= ~bit(part);  // out of stock
  }
  if (!(total > 0.0)) return false;  // only terminal worlds: keep the last belief
  std::vector<std::pair<Key, double>> entries;
  entries.reserve(next.size());
  double dropped = cut / total;
  for (const auto& kv : next) {
    const double q = kv.second / total;
    if (q < floor_) {
      dropped += q;
    } else {
      entries.emplace_back(kv.first, q);
    }
  }
  if (entries.size() > max_states_) {
    std::nth_element(entries.begin(), entries.begin() + static_cast<long>(max_states_), entries.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    for (size_t i = max_states_; i < entries.size(); ++i) dropped += entries[i].second;
    entries.resize(max_states_);
  }
  std::sort(entries.begin(), entries.end());  // a fixed order: sampling is reproducible
  const double kept = 1.0 - dropped;
  keys_.clear();
  probs_.clear();
  for (const auto& [key, q] : entries) {
    keys_.push_back(key);
    probs_.push_back(q / kept);
  }
  stats_.pruned_mass += dropped;
  stats_.states = keys_.size();
  stats_.peak_states = std::max(stats_.peak_states, keys_.size());
  rebuild_cumulative();
  // The maps of the step and the new support are alive at once at the end.
  stats_.peak_bytes = std::max(stats_.peak_bytes, work_bytes_ + map_bytes(next) + bytes() +
                                                      entries.capacity() * sizeof(entries[0]));
  return explained;
}

void ExactBelief::rebuild_cumulative() {
  cumulative_.resize(probs_.size());
  std::partial_sum(probs_.begin(), probs_.end(), cumulative_.begin());
}

AgrState ExactBelief::sample(Rng& rng) const {
  const double u = rng.uniform() * cumulative_.back();
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
  if (it == cumulative_.end()) --it;
  HiddenWorld h = unpack(keys_[static_cast<size_t>(it - cumulative_.begin())]);
  const uint32_t unknown = ~h.known & m_.part_mask();
  if (unknown) {  // the unresolved bits: fair coins (no draw when all are known)
    h.available |= static_cast<uint32_t>(rng.next()) & unknown;
    h.known = m_.part_mask();
  }
  if (h.flip) {  // the one wrong bit of the flip set
    h.available ^= bit(nth_bit(h.flip, rng.below(static_cast<uint32_t>(__builtin_popcount(h.flip)))));
    h.flip = 0;
  }
  return compose(h);
}

void ExactBelief::sample(size_t count, Rng& rng, std::vector<AgrState>& out) const {
  out.clear();
  out.reserve(count);
  for (size_t i = 0; i < count; ++i) out.push_back(sample(rng));
}

std::vector<double> ExactBelief::p_type() const {
  std::vector<double> out(static_cast<size_t>(m_.num_types()), 0.0);
  for (size_t i = 0; i < keys_.size(); ++i) out[unpack(keys_[i]).type] += probs_[i];
  for (auto& x : out) x = std::min(1.0, std::max(0.0, x));  // rounding of the sums
  return out;
}

namespace {
// Each world adds its probability to the parts of mask_of's first mask and half of it
// to those of the second.
template <class K, class F>
std::vector<double> part_marginal(int n, const std::vector<K>& keys, const std::vector<double>& probs,
                                  F&& mask_of) {
  std::vector<double> out(static_cast<size_t>(n), 0.0);
  for (size_t i = 0; i < keys.size(); ++i) {
    const auto [m, half] = mask_of(keys[i]);
    for (int p = 0; p < n; ++p) {
      if (m & (1u << p)) out[static_cast<size_t>(p)] += probs[i];
      if (half & (1u << p)) out[static_cast<size_t>(p)] += 0.5 * probs[i];
    }
  }
  for (auto& x : out) x = std::min(1.0, std::max(0.0, x));  // rounding of the sums
  return out;
}
}  // namespace

std::vector<double> ExactBelief::p_assembled() const {
  return part_marginal(m_.num_parts(), keys_, probs_,
                       [this](const Key& k) { return std::pair<uint32_t, uint32_t>(unpack(k).assembled, 0u); });
}

std::vector<double> ExactBelief::p_empty() const {
  const int n = m_.num_parts();
  std::vector<double> out(static_cast<size_t>(n), 0.0);
  for (size_t i = 0; i < keys_.size(); ++i) {
    const HiddenWorld h = unpack(keys_[i]);
    for (int p = 0; p < n; ++p) out[static_cast<size_t>(p)] += probs_[i] * (1.0 - h.p_at_hand(p));
  }
  for (auto& x : out) x = std::min(1.0, std::max(0.0, x));  // rounding of the sums
  return out;
}

std::vector<double> ExactBelief::p_needed() const {
  return part_marginal(m_.num_parts(), keys_, probs_,
                       [this](const Key& k) { return std::pair<uint32_t, uint32_t>(unpack(k).needed, 0u); });
}

double ExactBelief::p_complete() const {
  double out = 0.0;
  for (size_t i = 0; i < keys_.size(); ++i) out += unpack(keys_[i]).complete ? probs_[i] : 0.0;
  return out;
}

}  // namespace agr
