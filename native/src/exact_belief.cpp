// The exact belief of the AGR model (see exact_belief.hpp for why and when).
//
// The transition below enumerates what AgrModel::step samples, branch by branch:
// worker_decision (timed model) and worker_step (published chain), the draw of the
// worker's next part in closed form (up to m + 1 draws with replacement from a type of
// m parts of which u are not mounted: none with probability q^(m+1), q = (m − u)/m,
// each free part with (1 − q^(m+1))/u), and the delivery. tests/native/test_exact_belief.py
// checks it against sampled steps of the model and against an independent enumeration.
#include "agr/exact_belief.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace agr {
namespace {

constexpr uint32_t bit(int p) { return 1u << p; }
constexpr uint8_t kNoObject = 31;  // packed "no object"

}  // namespace

bool ExactBelief::supported(const AgrModel& model) {
  const int n = model.num_parts();
  if (n > 16) return false;
  const double joint = static_cast<double>(model.num_types()) * std::ldexp(1.0, 2 * n);
  return joint <= static_cast<double>(kMaxJointStates);
}

ExactBelief::ExactBelief(const AgrModel& model, size_t max_states, double floor)
    : m_(model), max_states_(max_states), floor_(floor) {
  if (model.num_parts() > 16)
    throw std::invalid_argument("exact belief: at most 16 parts (the packed hidden state)");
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

uint64_t ExactBelief::pack(const HiddenWorld& h) const {
  const uint64_t object = h.object == kNoPart ? kNoObject : h.object;
  return static_cast<uint64_t>(h.assembled & 0xFFFFu) | (static_cast<uint64_t>(h.available & 0xFFFFu) << 16) |
         (static_cast<uint64_t>(h.needed & 0xFFFFu) << 32) | (static_cast<uint64_t>(h.type & 7u) << 48) |
         (static_cast<uint64_t>(h.activity) << 51) | (static_cast<uint64_t>(h.result) << 53) |
         (static_cast<uint64_t>(h.complete) << 55) | (object << 56);
}

HiddenWorld ExactBelief::unpack(uint64_t key) const {
  HiddenWorld h;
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
  const double p = 1.0 / (static_cast<double>(k) * std::ldexp(1.0, n));
  for (int t = 0; t < k; ++t) {
    for (uint32_t available = 0; available < (1u << n); ++available) {
      HiddenWorld h;
      h.type = static_cast<uint8_t>(t);
      h.available = available;
      keys_.push_back(pack(h));
      probs_.push_back(p);
    }
  }
  stats_ = ExactBeliefStats{};
  stats_.states = stats_.peak_states = keys_.size();
  rebuild_cumulative();
}

double ExactBelief::likelihood(const HiddenWorld& h, int action, uint64_t observation, bool robust) const {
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
      if (timed) {
        if (n.available & b) {
          n.available &= ~b;
          n.assembled |= b;
          n.activity = Activity::Assemble;
        } else {
          n.activity = Activity::Wait;
          n.result = WorkerResult::Fail;
          n.needed |= b;
        }
      } else {
        n.activity = Activity::Assemble;
      }
      emit(n, each);
    }
  }
}

template <class Emit>
void ExactBelief::worker_decision(const HiddenWorld& h, double p, Emit& emit) const {
  // AgrModel::worker_decision, branch by branch.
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
    r.available |= bit(part);
    r.activity = Activity::Remove;
    r.object = static_cast<uint8_t>(part);
    if (e > 0.0) emit(r, p * e);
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
      if (n.available & b) {
        n.available &= ~b;
        n.assembled |= b;
      } else {
        n.result = WorkerResult::Fail;
        n.needed |= b;
      }
    } else if (n.activity == Activity::Remove) {
      const uint32_t b = bit(n.object);
      if (n.assembled & b) {
        n.assembled &= ~b;
        n.available |= b;
      } else {
        n.result = WorkerResult::Fail;
      }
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
  cur.reserve(in.size() * 2);
  for (const auto& [key, p] : in) {
    const HiddenWorld h = unpack(key);
    if (h.complete) continue;
    const double w = (part < 0 && weigh) ? p * likelihood(h, action, observation, robust_) : p;
    if (w > 0.0) cur[key] += w;
  }
  const double lost = m_.description().bring_lost;
  auto delivered = [&](const Distribution& d) {
    // AgrModel::bring: the box lost on the way (kBringLost, nothing changes in the
    // world), else delivered with probability bring_success, else failed.
    if (part < 0) return d;
    Distribution out;
    out.reserve(d.size() * 2);
    const double kept = 1.0 - lost;
    for (const auto& [key, p] : d) {
      const HiddenWorld h = unpack(key);
      HiddenWorld got = h;
      got.available |= bit(part);
      got.needed &= ~bit(part);
      if (kept * success > 0.0 && (!weigh || observation == kBringDelivered)) out[pack(got)] += p * kept * success;
      if (kept * (1.0 - success) > 0.0 && (!weigh || observation == kBringFailed))
        out[pack(h)] += p * kept * (1.0 - success);
      if (lost > 0.0 && (!weigh || observation == kBringLost)) out[pack(h)] += p * lost;
    }
    return out;
  };
  if (!timed_) {
    const Distribution robot = delivered(cur);
    Distribution out;
    out.reserve(robot.size() * 4);
    auto emit = [&](const HiddenWorld& n, double q) {
      if (q > 0.0) out[pack(n)] += q;
    };
    for (const auto& [key, p] : robot) worker_step(unpack(key), p, emit);
    return out;
  }
  auto decide = [&](const Distribution& d) {
    Distribution out;
    out.reserve(d.size() * 4);
    auto emit = [&](HiddenWorld n, double q) {
      if (!(q > 0.0)) return;
      // Only a waiting worker's object matters to the timed chain's future.
      if (n.activity != Activity::Wait) {
        n.activity = Activity::None;
        n.object = kNoPart;
        n.result = n.complete ? WorkerResult::Done : WorkerResult::Ok;
      }
      out[pack(n)] += q;
    };
    for (const auto& [key, p] : d) {
      const HiddenWorld h = unpack(key);
      if (h.complete) {
        emit(h, p);  // the chain stops at completion
      } else {
        worker_decision(h, p, emit);
      }
    }
    return out;
  };
  const auto kind = static_cast<size_t>(std::min(action, static_cast<int>(kFirstBring)));
  const double frac = decisions_frac_[kind];
  for (int i = 0; i < decisions_whole_[kind]; ++i) cur = decide(cur);
  if (frac > 0.0) {
    Distribution more = decide(cur);
    for (auto& kv : cur) kv.second *= 1.0 - frac;
    for (const auto& [key, p] : more) cur[key] += p * frac;
  }
  return delivered(cur);
}

void ExactBelief::transition(const HiddenWorld& world, int action, uint64_t observation, bool weigh,
                             std::vector<std::pair<HiddenWorld, double>>& out) const {
  if (action < 0 || action >= m_.num_actions()) throw std::invalid_argument("action: out of range");
  out.clear();
  Distribution in;
  in[pack(world)] = 1.0;
  const Distribution next = propagate(in, action, observation, weigh);
  std::vector<uint64_t> keys;
  for (const auto& kv : next)
    if (kv.second > 0.0) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());
  for (uint64_t k : keys) out.emplace_back(unpack(k), next.at(k));
}

bool ExactBelief::update(int action, uint64_t observation) {
  if (action < 0 || action >= m_.num_actions()) throw std::invalid_argument("action: out of range");
  ++stats_.updates;
  Distribution in;
  in.reserve(keys_.size());
  for (size_t i = 0; i < keys_.size(); ++i) in.emplace(keys_[i], probs_[i]);
  auto run = [&](bool robust) {
    robust_ = robust;
    Distribution out = propagate(in, action, observation, true);
    robust_ = false;
    return out;
  };
  auto mass = [](const Distribution& d) {
    double total = 0.0;
    for (const auto& kv : d) total += kv.second;
    return total;
  };
  Distribution next = run(false);
  double total = mass(next);
  const bool explained = total > 0.0;
  if (!explained) {
    ++stats_.unexplained;
    next = run(true);
    total = mass(next);
  }
  // The common estimates follow the real observation (as AgrModel::step applies it).
  const int part = AgrModel::bring_part(action);
  if (action == kPerceive) m_.update_assembled(base_, observation);
  if (action == kInspectInventory) m_.update_inventory(base_, observation);
  if (action == kInspectType) m_.update_type(base_, observation);
  if (part >= 0 && observation == kBringDelivered) m_.deliver(base_, part);
  if (part >= 0 && observation == kBringLost) base_.stocked &= ~bit(part);  // out of stock
  if (!(total > 0.0)) return false;  // only terminal worlds: keep the last belief
  std::vector<std::pair<uint64_t, double>> entries;
  entries.reserve(next.size());
  double dropped = 0.0;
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
  return compose(unpack(keys_[static_cast<size_t>(it - cumulative_.begin())]));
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
template <class F>
std::vector<double> part_marginal(int n, const std::vector<uint64_t>& keys, const std::vector<double>& probs,
                                  F&& mask_of) {
  std::vector<double> out(static_cast<size_t>(n), 0.0);
  for (size_t i = 0; i < keys.size(); ++i) {
    const uint32_t m = mask_of(keys[i]);
    for (int p = 0; p < n; ++p)
      if (m & (1u << p)) out[static_cast<size_t>(p)] += probs[i];
  }
  for (auto& x : out) x = std::min(1.0, std::max(0.0, x));  // rounding of the sums
  return out;
}
}  // namespace

std::vector<double> ExactBelief::p_assembled() const {
  return part_marginal(m_.num_parts(), keys_, probs_, [this](uint64_t k) { return unpack(k).assembled; });
}

std::vector<double> ExactBelief::p_empty() const {
  return part_marginal(m_.num_parts(), keys_, probs_,
                       [this](uint64_t k) { return ~unpack(k).available & m_.part_mask(); });
}

std::vector<double> ExactBelief::p_needed() const {
  return part_marginal(m_.num_parts(), keys_, probs_, [this](uint64_t k) { return unpack(k).needed; });
}

double ExactBelief::p_complete() const {
  double out = 0.0;
  for (size_t i = 0; i < keys_.size(); ++i) out += unpack(keys_[i]).complete ? probs_[i] : 0.0;
  return out;
}

}  // namespace agr
