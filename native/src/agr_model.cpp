// The AGR-POMDP generative model (spec §2–§6, §8). See agr_model.hpp for the design.
#include "agr/agr_model.hpp"

#include "agr/limits.hpp"

#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <cmath>
#include <new>
#include <type_traits>
#include <limits>
#include <stdexcept>
#include <utility>

namespace agr {
static_assert(std::is_trivially_copyable_v<AgrState>, "a particle is copied with a memcpy");
namespace {

constexpr uint32_t bit(int p) { return 1u << p; }

uint32_t reverse32(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// The parts of `left` that agree with the part of bit `b` on every attribute mask.
template <class... Masks>
uint32_t same_bits(uint32_t left, uint32_t b, Masks... masks) {
  uint32_t same = left;
  ((same &= (masks & b) ? masks : ~masks), ...);
  return same;
}

// n · log(x), with 0 · log(0) = 0: a likelihood factor that was never applied.
double evidence_term(int n, double log_x) { return n == 0 ? 0.0 : n * log_x; }

double binary_entropy(double p) { return -p * std::log2(p) - (1.0 - p) * std::log2(1.0 - p); }

void require(bool ok, const std::string& field, const std::string& message) {
  if (!ok) throw std::invalid_argument(field + ": " + message);
}

void validate(const HotelDescription& d) {
  const auto n = static_cast<int>(d.part_names.size());
  require(n >= 1, "hotel.parts", "a hotel needs at least one part");
  require(n <= kMaxParts, "hotel.parts",
          "at most " + std::to_string(kMaxParts) + " parts are supported, got " +
              std::to_string(n));
  const auto k = static_cast<int>(d.types.size());
  require(k >= 2, "hotel.types", "at least two hotel types are needed");
  require(k <= kMaxTypes, "hotel.types",
          "at most " + std::to_string(kMaxTypes) + " hotel types are supported");
  require(d.type_names.empty() || static_cast<int>(d.type_names.size()) == k, "hotel.types",
          "one name per type");
  for (int t = 0; t < k; ++t) {
    const std::string field =
        "hotel.types." + (d.type_names.empty() ? std::to_string(t) : d.type_names[static_cast<size_t>(t)]);
    const auto& parts = d.types[static_cast<size_t>(t)];
    require(!parts.empty(), field, "a hotel type needs at least one part");
    uint32_t seen = 0;
    for (int p : parts) {
      require(p >= 0 && p < n, field, "part index " + std::to_string(p) + " is out of range");
      require(!(seen & bit(p)), field, "part " + std::to_string(p) + " is listed twice");
      seen |= bit(p);
    }
    for (int u = 0; u < t; ++u) {
      uint32_t other = 0;
      for (int p : d.types[static_cast<size_t>(u)]) other |= bit(p);
      require(other != seen, field,
              "has the same parts as type " + (d.type_names.empty() ? std::to_string(u) : d.type_names[static_cast<size_t>(u)]) +
                  ": two types with one part set cannot be told apart");
    }
  }
  // Numbers: every field against its range in agr/limits.hpp (the schemas use the same).
  check_limit("hotel.model.accuracy", d.accuracy);
  check_limit("hotel.model.expertise", d.expertise);
  check_limit("hotel.model.pause", d.pause);
  check_limit("hotel.model.bring_success", d.bring_success);
  check_limit("hotel.model.bring_lost", d.bring_lost);
  check_limit("hotel.model.discount", d.discount);
  check_limit("hotel.model.horizon", d.horizon);
  check_limit("hotel.model.entropy_threshold", d.entropy_threshold);
  check_limit("hotel.model.assembled_floor", d.assembled_floor);
  const Rewards& r = d.rewards;
  const std::array<std::pair<const char*, double>, 12> rewards{{
      {"perceive", r.perceive}, {"inspect_type", r.inspect_type},
      {"inspect_type_ambiguous", r.inspect_type_ambiguous}, {"inspect_inventory", r.inspect_inventory},
      {"bring_failed", r.bring_failed}, {"bring_uninformed", r.bring_uninformed},
      {"bring_needed", r.bring_needed}, {"bring_anticipated", r.bring_anticipated},
      {"bring_unused", r.bring_unused}, {"assemble_ok", r.assemble_ok},
      {"assemble_failed", r.assemble_failed}, {"complete", r.complete}}};
  for (const auto& [name, value] : rewards)
    check_limit("hotel.model.rewards", value, std::string("hotel.model.rewards.") + name);
  const Shaping& sh = d.shaping;
  check_limit("hotel.model.shaping.weight", sh.weight);
  const std::array<std::pair<const char*, double>, 5> terms{{
      {"goal", sh.goal}, {"not_goal", sh.not_goal}, {"uncertain", sh.uncertain},
      {"done_bonus", sh.done_bonus}, {"needed_bonus", sh.needed_bonus}}};
  for (const auto& [name, value] : terms)
    check_limit("hotel.model.shaping", value, std::string("hotel.model.shaping.") + name);
  const Timing& tm = d.timing;
  if (tm.pace != 0.0) check_limit("hotel.model.timing.pace", tm.pace);
  const std::array<std::pair<const char*, double>, 4> durations{{
      {"perceive", tm.perceive}, {"inspect_type", tm.inspect_type},
      {"inspect_inventory", tm.inspect_inventory}, {"bring", tm.bring}}};
  for (const auto& [name, value] : durations) {
    const std::string field = std::string("hotel.model.timing.") + name;
    check_limit("hotel.model.timing", value, field);
    if (tm.pace != 0.0) check_limit("hotel.model.timing.decisions", value / tm.pace, field + " / pace");
  }
  require(tm.pace == 0.0 || d.rules.timed_steps, "hotel.model.timing",
          "timing goes beyond the published model: it needs profile 'assist' (rule timed_steps)");
  require(d.storage_parts.empty() || d.rules.finite_storage, "storage",
          "finite storage goes beyond the published model: it needs profile 'assist' "
          "(rule finite_storage)");
  require(d.bring_lost == 0.0 || d.rules.finite_storage, "hotel.model.bring_lost",
          "a lost box leaves its part out of stock: it needs rule finite_storage (profile 'assist')");
  for (int p : d.storage_parts)
    require(p >= 0 && p < n, "storage", "part index " + std::to_string(p) + " is out of range");
}

}  // namespace

AgrModel::AgrModel(HotelDescription description) : d_(std::move(description)) {
  validate(d_);
  n_ = static_cast<int>(d_.part_names.size());
  k_ = static_cast<int>(d_.types.size());
  all_ = n_ == 32 ? 0xFFFFFFFFu : (bit(n_) - 1u);
  uint32_t every = all_, some = 0;
  for (int t = 0; t < k_; ++t) {
    uint32_t m = 0;
    const auto& parts = d_.types[static_cast<size_t>(t)];
    type_size_[static_cast<size_t>(t)] = static_cast<uint8_t>(parts.size());
    for (size_t i = 0; i < parts.size(); ++i) {
      m |= bit(parts[i]);
      type_parts_[static_cast<size_t>(t)][i] = static_cast<uint8_t>(parts[i]);
    }
    type_mask_[static_cast<size_t>(t)] = m;
    every &= m;
    some |= m;
  }
  specific_ = some & ~every;
  for (int t = 0; t < k_; ++t) {
    const double size = type_size_[static_cast<size_t>(t)];
    for (int u = 0; u <= type_size_[static_cast<size_t>(t)]; ++u)
      draw_miss_[static_cast<size_t>(t)][static_cast<size_t>(u)] = Rng::threshold(std::pow((size - u) / size, size + 1.0));
  }
  for (int t = 0; t < k_; ++t)
    unique_evidence_[static_cast<size_t>(t)] = type_mask_[static_cast<size_t>(t)] & specific_;

  const double a = d_.accuracy;
  log_alpha_ = std::log(a);
  log_miss_ = a < 1.0 ? std::log(1.0 - a) : -std::numeric_limits<double>::infinity();
  log_floor_ = std::log(d_.assembled_floor);
  // Containers: P(empty) after k net "present" answers is (1-α)^k / ((1-α)^k + α^k).
  inv_threshold_ = 0;
  if (a >= 1.0 && !d_.rules.certain_unreliable) inv_threshold_ = 1;  // one answer is certain
  if (a > 0.5 && a < 1.0) {
    for (int k = 1; k < 4096; ++k) {
      const double le = std::pow(1.0 - a, k), lne = std::pow(a, k);
      if (entropy_reliable(le / (le + lne))) {
        inv_threshold_ = k;
        break;
      }
    }
  }
  // Assembled estimates: reliable iff |log L_A − log L_NA| reaches the logit of the
  // probability p* > 0.5 at which H(p*) = ε (H falls on (0.5, 1)).
  double lo = 0.5, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (binary_entropy(mid) > d_.entropy_threshold ? lo : hi) = mid;
  }
  logit_threshold_ = std::log(hi / (1.0 - hi));
  likely_floor_ = 1.0 - hi;
  // Rule recent_assembled_evidence: the window is one reading more than an estimate
  // needs, so one stray reading leaves a settled estimate reliable.
  assembled_window_ = 0;
  if (d_.rules.recent_assembled_evidence) {
    const double per_reading = log_alpha_ - log_miss_;  // +∞ for a perfect sensor
    int needed = 0;
    if (per_reading > 0.0)
      for (int k = 1; k < 4096 && needed == 0; ++k)
        if (k * per_reading >= logit_threshold_) needed = k;
    assembled_window_ = needed + 1;  // α ≤ 0.5: never reliable; the window is moot
  }

  finite_storage_ = !d_.storage_parts.empty();
  storage_ = finite_storage_ ? 0u : all_;
  for (int p : d_.storage_parts) storage_ |= bit(p);

  const Timing& tm = d_.timing;
  timed_ = tm.pace > 0.0;
  if (timed_) {
    const std::array<double, 4> seconds{tm.perceive, tm.inspect_type, tm.inspect_inventory, tm.bring};
    for (size_t i = 0; i < seconds.size(); ++i) {
      const double x = seconds[i] / tm.pace;
      decisions_whole_[i] = static_cast<int>(std::floor(x));
      decisions_frac_[i] = x - std::floor(x);
      discount_[i] = std::pow(d_.discount, x);
      t_decisions_frac_[i] = Rng::threshold(decisions_frac_[i]);
    }
  }
  dead_end_rollouts_ = d_.rules.dead_end_rollouts && timed_;
  {
    // Rule stalled_rollouts holds where a stalled delivery scores below every look: the
    // reward-aware, own-effect trials of the exact Δ, with the usual signs.
    const auto& rw = d_.rewards;
    const auto& sh = d_.shaping;
    const double cheapest_look = std::min({rw.perceive, rw.inspect_inventory});
    const double stalled_delivery = rw.bring_uninformed + std::max(rw.bring_unused, 0.0) +
                                    sh.weight * (-sh.not_goal + sh.uncertain);
    stalled_rollouts_ = d_.rules.stalled_rollouts && timed_ && d_.rules.reward_aware_rollouts &&
                        d_.rules.own_effect_rollouts && !d_.rules.published_delta && sh.weight >= 0.0 &&
                        sh.uncertain <= 0.0 && sh.not_goal <= 0.0 && rw.perceive == rw.inspect_inventory &&
                        stalled_delivery < cheapest_look && d_.bring_success >= 1.0;
  }
  t_accuracy_ = Rng::threshold(d_.accuracy);
  t_mistake_ = Rng::threshold(1.0 - d_.expertise);
  t_expertise_ = Rng::threshold(d_.expertise);
  t_pause_ = Rng::threshold(d_.pause);
  t_bring_lost_ = Rng::threshold(d_.bring_lost);
  t_bring_success_ = Rng::threshold(d_.bring_success);

  // Φ by its four inputs, each entry computed as potential_of computes it (the same
  // operations in the same order, so the table gives the same doubles).
  phi_.assign(static_cast<size_t>(4 * (n_ + 1) * (n_ + 1)), 0.0);
  for (int complete = 0; complete < 2; ++complete)
    for (int reliable = 0; reliable < 2; ++reliable)
      for (int needed = 0; needed <= n_; ++needed)
        for (int unreliable = 0; unreliable <= n_; ++unreliable)
          phi_[phi_index(complete != 0, reliable != 0, needed, unreliable)] =
              potential_of(complete != 0, reliable != 0, needed, unreliable);
  // Reliability of the PERCEIVE estimates by their evidence counts, for small counts.
  for (int yes = 0; yes < kSmallCounts; ++yes)
    for (int no = 0; no < kSmallCounts; ++no) {
      double la, lna;
      assembled_log_likelihoods(yes, no, la, lna);
      assembled_reliable_[static_cast<size_t>(yes * kSmallCounts + no)] = std::fabs(la - lna) >= logit_threshold_;
    }
  // Rule recent_assembled_evidence: the counts are a net count in [−w, w], so the
  // reliability is read by that count (the PERCEIVE update runs at every look).
  window_reliable_.assign(static_cast<size_t>(2 * assembled_window_ + 1), 0);
  for (int net = -assembled_window_; net <= assembled_window_; ++net) {
    State probe{};
    probe.asm_present[0] = static_cast<uint16_t>(std::max(net, 0));
    probe.asm_absent[0] = static_cast<uint16_t>(std::max(-net, 0));
    window_reliable_[static_cast<size_t>(net + assembled_window_)] = assembled_reliable(probe, 0) ? 1 : 0;
  }
}

bool AgrModel::entropy_reliable(double p) const {
  if (std::isnan(p)) return false;  // an undefined estimate is never reliable
  // Rule certain_unreliable (quirk, spec §4): p exactly 0 or 1 is not reliable.
  if (p <= 0.0 || p >= 1.0) return !d_.rules.certain_unreliable;
  return binary_entropy(p) <= d_.entropy_threshold;
}

uint64_t AgrModel::encode(uint32_t mask) const {
  return static_cast<uint64_t>(reverse32(mask & all_) >> (32 - n_));
}

uint32_t AgrModel::decode(uint64_t obs) const {
  return reverse32(static_cast<uint32_t>(obs) << (32 - n_)) & all_;
}

void AgrModel::sample_initial(State& s, Rng& rng) const {
  s = State{};
  s.type = static_cast<uint8_t>(rng.below(static_cast<uint32_t>(k_)));
  s.available = static_cast<uint32_t>(rng.next()) & all_;  // each part a fair coin
  s.stocked = storage_;
  refresh_type(s);
}

uint64_t AgrModel::noisy_bits(uint32_t mask, Rng& rng) const {
  if (!rng.chance(t_accuracy_)) mask ^= bit(static_cast<int>(rng.below(static_cast<uint32_t>(n_))));
  return encode(mask);
}

uint64_t AgrModel::observe_workspace(const State& s, Rng& rng) const {
  return noisy_bits(s.assembled, rng);
}

uint64_t AgrModel::observe_inventory(const State& s, Rng& rng) const {
  return noisy_bits(s.available, rng);
}

uint32_t AgrModel::consistent_types(uint32_t assembled) const {
  uint32_t out = 0;
  for (int t = 0; t < k_; ++t)
    if ((assembled & ~type_mask_[static_cast<size_t>(t)]) == 0) out |= bit(t);
  return out;
}

bool AgrModel::type_informative(uint32_t assembled) const {
  if (d_.rules.consistent_types) {
    const int c = __builtin_popcount(consistent_types(assembled));
    return c >= 1 && c < k_;
  }
  // Published: the assembled type-specific parts point to exactly one type (for two
  // types: "some A-only part" differs from "some B-only part").
  int pointing = 0;
  for (int t = 0; t < k_; ++t) pointing += (assembled & unique_evidence_[static_cast<size_t>(t)]) != 0;
  return pointing == 1;
}

uint64_t AgrModel::observe_type(const State& s, Rng& rng) const {
  if (!type_informative(s.assembled)) return 0;
  int t = s.type;
  if (!rng.chance(t_accuracy_)) {
    const auto r = static_cast<int>(rng.below(static_cast<uint32_t>(k_ - 1)));
    t = r >= t ? r + 1 : r;
  }
  return static_cast<uint64_t>(1 + t);
}

double AgrModel::observation_likelihood(const State& s, int action, uint64_t obs) const {
  const double a = d_.accuracy;
  if (action == kInspectType) {
    if (!type_informative(s.assembled)) return obs == 0 ? 1.0 : 0.0;
    if (obs == 0 || obs > static_cast<uint64_t>(k_)) return 0.0;
    return static_cast<int>(obs - 1) == s.type ? a : (1.0 - a) / (k_ - 1);
  }
  if (action != kPerceive && action != kInspectInventory) return 1.0;
  // One uniformly chosen bit flipped with probability 1 − α (noisy_bits).
  const uint32_t truth = action == kPerceive ? s.assembled : s.available;
  const int wrong = __builtin_popcount((decode(obs) ^ truth) & all_);
  if (wrong == 0) return a;
  return wrong == 1 ? (1.0 - a) / n_ : 0.0;
}

void AgrModel::assembled_log_likelihoods(const State& s, int p, double& la, double& lna) const {
  const auto i = static_cast<size_t>(p);
  assembled_log_likelihoods(s.asm_present[i], s.asm_absent[i], la, lna);
}

void AgrModel::assembled_log_likelihoods(int yes, int no, double& la, double& lna) const {
  la = evidence_term(yes, log_alpha_) + evidence_term(no, log_miss_);
  lna = evidence_term(no, log_alpha_) + evidence_term(yes, log_miss_);
  // Rule clamp_assembled (quirk, spec §4): both likelihoods are clamped at the floor
  // after every update; clamping is absorbing, so the clamped value is max(floor, product).
  if (d_.rules.clamp_assembled) {
    la = std::max(log_floor_, la);
    lna = std::max(log_floor_, lna);
  }
}

bool AgrModel::assembled_reliable(const State& s, int p) const {
  const auto i = static_cast<size_t>(p);
  const int yes = s.asm_present[i], no = s.asm_absent[i];
  if (yes < kSmallCounts && no < kSmallCounts)
    return assembled_reliable_[static_cast<size_t>(yes * kSmallCounts + no)];
  double la, lna;
  assembled_log_likelihoods(yes, no, la, lna);
  return std::fabs(la - lna) >= logit_threshold_;
}

void AgrModel::update_assembled(State& s, uint64_t obs) const {
  const uint32_t seen = decode(obs);
  uint32_t reliable = 0;
  if (assembled_window_ > 0) {  // rule recent_assembled_evidence: keep the net count only
    const int w = assembled_window_;
    for (int p = 0; p < n_; ++p) {
      const auto i = static_cast<size_t>(p);
      const int reading = (seen & bit(p)) ? 1 : -1;
      const int net = std::clamp(static_cast<int>(s.asm_present[i]) - static_cast<int>(s.asm_absent[i]) + reading, -w, w);
      s.asm_present[i] = static_cast<uint16_t>(std::max(net, 0));
      s.asm_absent[i] = static_cast<uint16_t>(std::max(-net, 0));
      if (window_reliable_[static_cast<size_t>(net + w)]) reliable |= bit(p);
    }
    s.asm_reliable = reliable;
    return;
  }
  for (int p = 0; p < n_; ++p) {
    const auto i = static_cast<size_t>(p);
    auto& counter = (seen & bit(p)) ? s.asm_present[i] : s.asm_absent[i];
    if (counter < std::numeric_limits<uint16_t>::max()) ++counter;
    if (assembled_reliable(s, p)) reliable |= bit(p);
  }
  s.asm_reliable = reliable;
}

namespace {
// One inventory answer's change of a container's net "present" count, saturating.
[[maybe_unused]] int16_t counted(int16_t e, uint32_t present) {
  const int next = static_cast<int>(e) + (present ? 1 : -1);
  return static_cast<int16_t>(std::clamp(next, static_cast<int>(std::numeric_limits<int16_t>::min()),
                                         static_cast<int>(std::numeric_limits<int16_t>::max())));
}
}  // namespace

uint32_t AgrModel::counted_inventory(const std::array<int16_t, kMaxParts>& evidence, uint32_t seen,
                                     int16_t* out) const {
  // Every container's net count after one answer (+1 "present", −1 "absent",
  // saturating) and which of them then pass the entropy test (|count| ≥ threshold).
  const int threshold = inv_threshold_ <= 0 ? std::numeric_limits<int>::max() : inv_threshold_;
  uint32_t reliable = 0;
#if defined(__SSE2__)
  // Eight containers at a time; the array holds kMaxParts counts, so the last block
  // never reads past it (lanes beyond the hotel's parts are masked off at the end).
  const __m128i lane_bits = _mm_setr_epi16(1, 2, 4, 8, 16, 32, 64, 128);
  const __m128i one = _mm_set1_epi16(1);
  const int capped = std::min(threshold, 32767);
  const __m128i high = _mm_set1_epi16(static_cast<int16_t>(capped - 1));   // e > thr − 1
  const __m128i low = _mm_set1_epi16(static_cast<int16_t>(1 - capped));    // e < 1 − thr
  for (int base = 0; base < n_; base += 8) {
    const __m128i e = _mm_loadu_si128(reinterpret_cast<const __m128i*>(evidence.data() + base));
    const __m128i bits = _mm_set1_epi16(static_cast<int16_t>((seen >> base) & 0xFFu));
    const __m128i present = _mm_cmpeq_epi16(_mm_and_si128(bits, lane_bits), lane_bits);
    const __m128i next = _mm_or_si128(_mm_and_si128(present, _mm_adds_epi16(e, one)),
                                      _mm_andnot_si128(present, _mm_subs_epi16(e, one)));
    if (out) _mm_storeu_si128(reinterpret_cast<__m128i*>(out + base), next);
    const __m128i ok = _mm_or_si128(_mm_cmpgt_epi16(next, high), _mm_cmplt_epi16(next, low));
    const auto lanes = static_cast<uint32_t>(_mm_movemask_epi8(_mm_packs_epi16(ok, _mm_setzero_si128())));
    reliable |= (lanes & 0xFFu) << base;
  }
  if (threshold > 32767) reliable = 0;  // a count never reaches it
#else
  for (int p = 0; p < n_; ++p) {
    const int16_t e = counted(evidence[static_cast<size_t>(p)], (seen >> p) & 1u);
    if (out) out[p] = e;
    reliable |= static_cast<uint32_t>(std::abs(static_cast<int>(e)) >= threshold) << p;
  }
#endif
  return reliable & all_;
}

uint32_t AgrModel::inventory_reliable_after(const State& s, uint32_t seen) const {
  if (inv_threshold_ <= 0) return 0;
  return counted_inventory(s.inv_evidence, seen, nullptr);
}

void AgrModel::update_inventory(State& s, uint64_t obs) const {
  const uint32_t seen = decode(obs);
  std::array<int16_t, kMaxParts> next = s.inv_evidence;
  const uint32_t reliable = counted_inventory(s.inv_evidence, seen, next.data());
  // Only the hotel's containers: the block's lanes beyond them keep their (zero) counts.
  std::copy_n(next.begin(), n_, s.inv_evidence.begin());
  s.inv_reliable = inv_threshold_ <= 0 ? 0u : reliable;
  s.inv_delivered = 0;  // P(empty) is recomputed from the likelihoods again
  s.inv_flipped = 0;
}

double AgrModel::type_log_likelihoods(const State& s, std::array<double, kMaxTypes>& logl) const {
  return type_log_likelihoods(s.type_hits, s.type_answers, s.type_prior, logl);
}

double AgrModel::type_log_likelihoods(const std::array<uint16_t, kMaxTypes>& type_hits, int answers,
                                      const std::array<float, kMaxTypes>& prior,
                                      std::array<double, kMaxTypes>& logl) const {
  // L_t = α^hits_t · ((1−α)/(K−1))^(answers − hits_t); for two types this is the
  // published (L_T, L_NT) pair. Returns the largest log-likelihood (−∞: all are 0).
  const double log_other = d_.accuracy < 1.0 ? std::log((1.0 - d_.accuracy) / (k_ - 1))
                                             : -std::numeric_limits<double>::infinity();
  double top = -std::numeric_limits<double>::infinity();
  for (int t = 0; t < k_; ++t) {
    const int hits = type_hits[static_cast<size_t>(t)];
    logl[static_cast<size_t>(t)] = evidence_term(hits, log_alpha_) + evidence_term(answers - hits, log_other) +
                                   static_cast<double>(prior[static_cast<size_t>(t)]);
    top = std::max(top, logl[static_cast<size_t>(t)]);
  }
  return top;
}

void AgrModel::refresh_type(State& s) const {
  type_estimate(s.type_hits, s.type_answers, s.type_prior, s.type_reliable, s.believed_type);
  if (!d_.rules.consistent_types) return;
  // Rule consistent_types: the types still likely, for informed deliveries.
  std::array<double, kMaxTypes> logl{};
  const double top = type_log_likelihoods(s, logl);
  uint8_t likely = 0;
  if (!std::isfinite(top)) {
    likely = static_cast<uint8_t>(bit(k_) - 1u);  // undefined estimate: every type
  } else {
    double total = 0.0;
    for (int t = 0; t < k_; ++t) total += std::exp(logl[static_cast<size_t>(t)] - top);
    for (int t = 0; t < k_; ++t)
      if (std::exp(logl[static_cast<size_t>(t)] - top) / total >= likely_floor_) likely |= static_cast<uint8_t>(bit(t));
  }
  s.likely_types = likely;
}

void AgrModel::type_estimate(const std::array<uint16_t, kMaxTypes>& hits, int answers,
                             const std::array<float, kMaxTypes>& prior, bool& reliable,
                             uint8_t& believed_type) const {
  std::array<double, kMaxTypes> logl{};
  const double top = type_log_likelihoods(hits, answers, prior, logl);
  if (!std::isfinite(top)) {
    // Rule: contradictory answers under a perfect sensor leave every likelihood at 0;
    // the estimate is undefined, hence unreliable, and the believed type is the last
    // one (what "P(A) > 0.5" gives for two types).
    reliable = false;
    believed_type = static_cast<uint8_t>(k_ - 1);
    return;
  }
  std::array<double, kMaxTypes> prob{};
  double total = 0.0;
  for (int t = 0; t < k_; ++t) total += (prob[static_cast<size_t>(t)] = std::exp(logl[static_cast<size_t>(t)] - top));
  double entropy = 0.0, best = -1.0;
  bool certain = false;
  int believed = 0;
  for (int t = 0; t < k_; ++t) {
    const double p = prob[static_cast<size_t>(t)] / total;
    if (p > 0.0) entropy -= p * std::log2(p);
    if (p >= 1.0) certain = true;
    if (p >= best) {  // ties go to the later type: "P(A) > 0.5 means A"
      best = p;
      believed = t;
    }
  }
  entropy /= std::log2(static_cast<double>(k_));
  // Rule certain_unreliable (quirk, spec §4): a probability of exactly 1 is not reliable.
  reliable = certain ? !d_.rules.certain_unreliable : entropy <= d_.entropy_threshold;
  believed_type = static_cast<uint8_t>(believed);
}

void AgrModel::set_type_posterior(State& s, const std::vector<double>& p_type) const {
  // The answers' own log-likelihoods (no prior), then prior = log p − that, shifted so
  // that the largest is 0 (float keeps the state small; the shift changes nothing).
  std::array<double, kMaxTypes> answers{};
  type_log_likelihoods(s.type_hits, s.type_answers, std::array<float, kMaxTypes>{}, answers);
  constexpr double kLogFloor = -60.0;  // log of a probability below e^-60 counts as that
  std::array<double, kMaxTypes> prior{};
  double top = -std::numeric_limits<double>::infinity();
  for (int t = 0; t < k_; ++t) {
    const auto i = static_cast<size_t>(t);
    const double p = i < p_type.size() ? p_type[i] : 0.0;
    const double lp = p > 0.0 ? std::max(kLogFloor, std::log(p)) : kLogFloor;
    // A type the answers rule out (perfect sensor) stays ruled out whatever the prior.
    prior[i] = std::isfinite(answers[i]) ? lp - answers[i] : 0.0;
    top = std::max(top, prior[i]);
  }
  for (int t = 0; t < kMaxTypes; ++t) {
    const auto i = static_cast<size_t>(t);
    s.type_prior[i] = t < k_ && std::isfinite(top) ? static_cast<float>(prior[i] - top) : 0.0f;
  }
  refresh_type(s);
  if (!s.type_assumed && s.type_reliable) s.type_assumed = true;
}

void AgrModel::update_type(State& s, uint64_t obs) const {
  if (obs == 0) return;  // ambiguous: no evidence
  const auto t = static_cast<size_t>(obs - 1);
  if (s.type_hits[t] < std::numeric_limits<uint16_t>::max()) ++s.type_hits[t];
  if (s.type_answers < std::numeric_limits<uint16_t>::max()) ++s.type_answers;
  refresh_type(s);
  if (!s.type_assumed && s.type_reliable) s.type_assumed = true;
}

uint32_t AgrModel::type_informed_parts(const State& s) const {
  // Rule type_guesses_by_world: the sampled world's type decides (a planner's objective).
  if (d_.rules.type_guesses_by_world) return type_mask_[s.type];
  if (!d_.rules.consistent_types) return s.type_assumed ? type_mask_[s.believed_type] : 0;
  if (s.likely_types == 0) return 0;
  uint32_t ok = all_;
  for (uint32_t m = s.likely_types; m; m &= m - 1) ok &= type_mask_[static_cast<size_t>(__builtin_ctz(m))];
  return ok;
}

BringRewards AgrModel::bring_rewards(const State& s) const {
  const auto& r = d_.rewards;
  BringRewards out;
  // Informed: both estimates reliable, the part neither mounted nor at hand, and for a
  // type-specific part the type test (type_informed) passed.
  uint32_t informed = s.inv_reliable & s.asm_reliable & ~s.assembled & ~s.available & all_;
  informed &= ~specific_ | type_informed_parts(s);
  out.needed = informed & s.needed;
  out.anticipated = informed & ~s.needed;
  out.unused = ~type_mask_[s.type] & all_;
  out.bring_needed = r.bring_needed;
  out.bring_anticipated = r.bring_anticipated;
  out.bring_uninformed = r.bring_uninformed;
  out.bring_unused = r.bring_unused;
  return out;
}

double AgrModel::bring_reward(const State& s, int part) const { return bring_rewards(s).of(part); }

bool AgrModel::type_informed(const State& s, uint32_t b) const {
  if (!d_.rules.consistent_types)
    return s.type_assumed && (type_mask_[s.believed_type] & b);
  for (uint32_t m = s.likely_types; m; m &= m - 1)
    if (!(type_mask_[static_cast<size_t>(__builtin_ctz(m))] & b)) return false;
  return s.likely_types != 0;
}

void AgrModel::deliver(State& s, int part) const {
  const uint32_t b = bit(part);
  // Rule delivery_zeroes_empty (quirk, spec §5): the container's likelihoods reset to
  // 1 but P(empty) is set to exactly 0, which the entropy test judges unreliable until
  // the next inspection (unless rule certain_unreliable is off); without the rule
  // P(empty) is the 0.5 of reset likelihoods, never reliable.
  s.inv_evidence[static_cast<size_t>(part)] = 0;
  s.inv_flipped &= ~b;
  s.inv_reliable = delivered_reliable(s.inv_reliable, part);
  if (d_.rules.delivery_zeroes_empty) {
    s.inv_delivered |= b;
  } else {
    s.inv_delivered &= ~b;
  }
  s.available |= b;
  s.needed &= ~b;
  if (finite_storage_) s.stocked &= ~b;
}

uint32_t AgrModel::changed_by_delivery(uint32_t inv_reliable) const {
  const bool zero_is_reliable = d_.rules.delivery_zeroes_empty && !d_.rules.certain_unreliable;
  return zero_is_reliable ? ~inv_reliable : inv_reliable;
}

uint32_t AgrModel::delivered_reliable(uint32_t inv_reliable, int part) const {
  const uint32_t b = bit(part);
  const bool zero_is_reliable = d_.rules.delivery_zeroes_empty && !d_.rules.certain_unreliable;
  return zero_is_reliable ? (inv_reliable | b) : (inv_reliable & ~b);
}

int AgrModel::draw_part(const State& s, Rng& rng) const {
  int t = s.type;
  if (rng.chance(t_mistake_)) {  // a mistake: work from another type's parts
    const auto o = static_cast<int>(rng.below(static_cast<uint32_t>(k_ - 1)));
    t = o >= t ? o + 1 : o;
  }
  // The spec's len(type) + 1 draws with replacement, in closed form: with u of the
  // type's `size` parts not mounted, every draw hits a mounted part with probability
  // ((size − u) / size)^(size + 1), and the first draw that does not is uniform over
  // the u open parts. Two random numbers instead of up to size + 1.
  const auto ti = static_cast<size_t>(t);
  const uint32_t open = type_mask_[ti] & ~s.assembled;
  const int u = __builtin_popcount(open);
  if (u == 0) return -1;
  if (rng.chance(draw_miss_[ti][static_cast<size_t>(u)])) return -1;
  return nth_bit(open, rng.below(static_cast<uint32_t>(u)));
}

WorkerChoice AgrModel::worker_choice(const State& s, Rng& rng) const {
  const uint32_t required = type_mask_[s.type];
  const uint32_t wrong = s.assembled & ~required;
  if ((s.assembled & required) == required && wrong == 0) return {WorkerMove::Complete, -1};
  if (wrong && rng.chance(t_expertise_))  // lowest index first
    return {WorkerMove::Remove, __builtin_ctz(wrong)};
  if (rng.chance(t_pause_)) return {WorkerMove::Pause, -1};
  const int p = draw_part(s, rng);
  return p < 0 ? WorkerChoice{WorkerMove::Idle, -1} : WorkerChoice{WorkerMove::Fetch, p};
}

void AgrModel::worker_step(State& s, Rng& rng, double& reward, bool& done) const {
  if (s.complete) {
    s.activity = Activity::None;
    s.object = kNoPart;
    done = true;
  } else {
    done = false;
    const uint32_t required = type_mask_[s.type];
    const uint32_t wrong = s.assembled & ~required;
    if ((s.assembled & required) == required && wrong == 0) {
      s.complete = true;
      s.activity = Activity::None;
      s.object = kNoPart;
    } else if (s.activity == Activity::None) {
      const WorkerChoice c = worker_choice(s, rng);
      s.object = kNoPart;
      if (c.move == WorkerMove::Remove || c.move == WorkerMove::Fetch) {
        s.activity = c.move == WorkerMove::Remove ? Activity::Remove : Activity::Assemble;
        s.object = static_cast<uint8_t>(c.part);
      }
    } else if (s.activity == Activity::Assemble) {
      s.activity = s.result == WorkerResult::Ok ? Activity::None : Activity::Wait;
    } else {  // Wait and Remove last one step
      s.activity = Activity::None;
    }
  }
  const auto& r = d_.rewards;
  s.result = WorkerResult::Ok;
  if (s.activity == Activity::None && s.complete) {
    // Rule completion_paid_twice (quirk, spec §5): paid on the completion step and
    // again on the terminal step.
    s.result = WorkerResult::Done;
    if (!done || d_.rules.completion_paid_twice) reward += r.complete;
  } else if (s.activity == Activity::Assemble) {
    const uint32_t b = bit(s.object);
    if (s.available & b) {
      s.available &= ~b;
      s.assembled |= b;
      reward += r.assemble_ok;
    } else {
      s.result = WorkerResult::Fail;
      ++s.failed_decisions;
      reward += r.assemble_failed;
    }
  } else if (s.activity == Activity::Remove) {
    const uint32_t b = bit(s.object);
    if (s.assembled & b) {
      s.assembled &= ~b;
      s.available |= b;
    } else {
      s.result = WorkerResult::Fail;
    }
  }
}

void AgrModel::sense(State& s, int action, Rng& rng, StepResult& out) const {
  const auto& r = d_.rewards;
  if (action == kInspectInventory) {
    out.reward += r.inspect_inventory;
    out.observation = observe_inventory(s, rng);
    update_inventory(s, out.observation);
  } else if (action == kInspectType) {
    out.observation = observe_type(s, rng);
    out.reward += out.observation == 0 ? r.inspect_type_ambiguous : r.inspect_type;
    update_type(s, out.observation);
  } else {
    out.reward += r.perceive;
    out.observation = observe_workspace(s, rng);
    update_assembled(s, out.observation);
  }
}

void AgrModel::bring(State& s, int part, Rng& rng, StepResult& out) const {
  // Beyond the published model (no draw when bring_lost is 0, so runs without it repeat):
  // the box is lost on the way, the part is out of stock and was not delivered.
  if (d_.bring_lost > 0.0 && rng.chance(t_bring_lost_)) {
    out.observation = kBringLost;
    out.reward += d_.rewards.bring_failed;
    s.stocked &= ~bit(part);
    return;
  }
  if (rng.chance(t_bring_success_)) {
    out.observation = 1;
    out.reward += bring_reward(s, part);  // evaluated before the restock
    deliver(s, part);
  } else {
    out.observation = 0;
    out.reward += d_.rewards.bring_failed;
  }
}

StepResult AgrModel::step(State& s, int action, Rng& rng) const {
  if (timed_) return timed_step(s, action, rng);
  StepResult out;
  out.observation = 1;
  if (action >= kFirstBring) {
    bring(s, action - kFirstBring, rng, out);
  } else {
    sense(s, action, rng, out);
  }
  worker_step(s, rng, out.reward, out.terminal);
  if (s.activity == Activity::Assemble && s.result == WorkerResult::Fail) s.needed |= bit(s.object);
  return out;
}

StepResult AgrModel::timed_step(State& s, int action, Rng& rng) const {
  // A perception sees the state before the worker moves (spec §4); a delivery arrives
  // at the end of its trip, after the worker's decisions during it.
  StepResult out;
  out.observation = 1;
  if (action < kFirstBring) sense(s, action, rng, out);
  advance_worker(s, action, rng, out);
  if (action >= kFirstBring) bring(s, action - kFirstBring, rng, out);
  return out;
}

int AgrModel::worker_decisions(int action, Rng& rng) const {
  const auto kind = static_cast<size_t>(std::min(action, static_cast<int>(kFirstBring)));
  return decisions_whole_[kind] + (rng.chance(t_decisions_frac_[kind]) ? 1 : 0);
}

void AgrModel::advance_worker(State& s, int action, Rng& rng, StepResult& out) const {
  const int decisions = s.complete ? 0 : worker_decisions(action, rng);
  advance_worker_by(s, decisions, out, rng);
}

void AgrModel::advance_worker_by(State& s, int decisions, StepResult& out, Rng& rng) const {
  if (s.complete) {
    // The step after completion is terminal, whatever its duration (spec §5, with the
    // second completion reward of rule completion_paid_twice).
    s.activity = Activity::None;
    s.object = kNoPart;
    s.result = WorkerResult::Done;
    if (d_.rules.completion_paid_twice) out.reward += d_.rewards.complete;
    out.terminal = true;
  } else {
    for (; decisions > 0 && !s.complete; --decisions) worker_decision(s, rng, out.reward);
  }
}

double AgrModel::dead_end_return(State& s, int steps, bool shaped, Rng& rng) const {
  // Why a dead end ends the rollout: nothing the robot does can finish the hotel, so the
  // rollout policy there mostly looks, and a rollout that met one (a 2 % lost box on
  // the way) ran its policy's one-step trials to the depth limit: ending it here makes a
  // RAGE search on the workshop model 1.29× faster per CPU second (README, "Speed of the
  // deployed model").
  const double look = d_.rewards.perceive;
  const double gamma = discount(kPerceive);
  // Step i of the tail earns γ^i·(look + the worker's reward in it + w·Δ). Δ is the
  // change of Φ, which a look leaves alone here: only the worker's decisions move it.
  auto worker_moves = [&](int decisions, double& reward) {
    StepResult r;
    if (shaped) {
      const Probe before = probe(s);
      advance_worker_by(s, decisions, r, rng);
      reward += r.reward + d_.shaping.weight * shaping_delta(before, s, kPerceive);
    } else {
      advance_worker_by(s, decisions, r, rng);
      reward += r.reward;
    }
  };
  const double frac = decisions_frac_[kPerceive];
  if (decisions_whole_[kPerceive] > 0 || frac <= 0.0 || frac >= 1.0) {
    double total = 0.0, weight = 1.0;
    for (int i = 0; i < steps; ++i) {
      double reward = look;
      worker_moves(worker_decisions(kPerceive, rng), reward);
      total += weight * reward;
      weight *= gamma;
    }
    return total;
  }
  // A look holds at most one worker decision (with probability frac): the looks' costs
  // in closed form, and the steps with a decision found by geometric gaps (one random
  // number per decision instead of one per look).
  double total = look * (gamma >= 1.0 ? steps : (1.0 - std::pow(gamma, steps)) / (1.0 - gamma));
  const double log_miss = std::log1p(-frac);
  for (int i = 0;; ++i) {
    i += static_cast<int>(std::min(std::floor(std::log1p(-rng.uniform()) / log_miss), 1e9));
    if (i >= steps) break;
    double reward = 0.0;
    worker_moves(1, reward);
    total += std::pow(gamma, i) * reward;
  }
  return total;
}

bool AgrModel::stalled(const State& s) const {
  if (!stalled_rollouts_ || s.complete) return false;
  // The type estimate cannot change: assumed (INSPECT_TYPE is no longer a candidate), or
  // no type-specific part mounted or at hand, and none can come to hand but by a delivery.
  if (!s.type_assumed && (specific_ & (s.assembled | s.available))) return false;
  const uint32_t lacking = type_mask_[s.type] & ~(s.assembled | s.available) & all_;
  const uint32_t guesses = specific_ & ~type_informed_parts(s) & s.inv_reliable;
  if (lacking == 0 || (lacking & ~guesses) != 0) return false;
  // And no other delivery can beat a look now (a part at hand flagged needed, say).
  return bound_of_deliveries(s, s.stocked & all_) < d_.rewards.perceive;
}

double AgrModel::stalled_return(State& s, int steps, bool shaped, Rng& rng) const {
  const double looks = dead_end_return(s, steps, shaped, rng);
  if (!shaped || steps == 0) return looks;
  return looks - d_.shaping.weight * d_.shaping.uncertain * unreliable_containers(s);
}

void AgrModel::worker_decision(State& s, Rng& rng, double& reward) const {
  const auto& r = d_.rewards;
  // A worker waiting for a part that has arrived takes it at once.
  const bool arrived = s.activity == Activity::Wait && (s.available & bit(s.object));
  s.result = WorkerResult::Ok;
  int target = s.object;
  if (!arrived) {
    const WorkerChoice c = worker_choice(s, rng);
    s.activity = Activity::None;
    s.object = kNoPart;
    switch (c.move) {
      case WorkerMove::Complete:
        s.complete = true;
        s.result = WorkerResult::Done;
        reward += r.complete;
        return;
      case WorkerMove::Remove:  // it is mounted, so this succeeds
        s.assembled &= ~bit(c.part);
        s.available |= bit(c.part);
        s.activity = Activity::Remove;
        s.object = static_cast<uint8_t>(c.part);
        return;
      case WorkerMove::Pause:
      case WorkerMove::Idle:  // every draw hit a mounted part
        return;
      case WorkerMove::Fetch:
        target = c.part;
        break;
    }
  }
  const uint32_t b = bit(target);
  s.object = static_cast<uint8_t>(target);
  if (s.available & b) {
    s.available &= ~b;
    s.assembled |= b;
    s.activity = Activity::Assemble;
    reward += r.assemble_ok;
  } else {  // missing: the worker waits for it until its next decision
    s.activity = Activity::Wait;
    s.result = WorkerResult::Fail;
    s.needed |= b;
    ++s.failed_decisions;
    reward += r.assemble_failed;
  }
}

namespace {
// Metropolis–Hastings acceptance of a move whose likelihood ratio is exp(log_ratio).
bool metropolis(double log_ratio, Rng& rng) {
  if (std::isnan(log_ratio) || log_ratio >= 0.0) return true;  // NaN: neither is possible
  return std::isfinite(log_ratio) && rng.uniform() < std::exp(log_ratio);
}
}  // namespace

bool AgrModel::assist_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const {
  // Moves that respect what the particle's own evidence counts say, so that refilling
  // the belief does not wash out what was seen many steps ago (the published moves
  // propose any fact uniformly and check at most the last observation).
  const int p = static_cast<int>(rng.below(static_cast<uint32_t>(n_)));
  const uint32_t b = bit(p);
  switch (rng.below(3)) {
    case 0: {  // the inventory held, or lacked, this part from the start
      s.available ^= b;
      s.inv_flipped ^= b;
      if (last_action == kFirstBring + p && last_obs == 1 && !(s.available & b)) return false;
      // The inventory answers since the container's last reset: net e "present".
      const double e = s.inv_evidence[static_cast<size_t>(p)];
      const double log_odds = e * (log_alpha_ - log_miss_);  // log L(present) − log L(absent)
      return metropolis((s.available & b) ? log_odds : -log_odds, rng);
    }
    case 1: {  // the worker mounted this part from the inventory, or put it back
      if (!((s.available ^ s.assembled) & b)) return false;  // missing, or both: no such move
      s.available ^= b;
      s.assembled ^= b;
      return true;
    }
    default: {  // the worker builds another type, weighed by the INSPECT_TYPE answers
      const int before = s.type;
      s.type = static_cast<uint8_t>(rng.below(static_cast<uint32_t>(k_)));
      if (s.type == before) return true;
      std::array<double, kMaxTypes> logl{};
      type_log_likelihoods(s, logl);
      return metropolis(logl[s.type] - logl[static_cast<size_t>(before)], rng);
    }
  }
}

bool AgrModel::local_move(State& s, int last_action, uint64_t last_obs, Rng& rng) const {
  const bool moved = d_.rules.evidence_moves ? assist_move(s, last_action, last_obs, rng)
                                             : perturb(s, last_action, last_obs, rng);
  if (!moved) return false;
  if (!d_.rules.explain_last_observation) return true;
  // Rule explain_last_observation: every transformed particle must explain the last
  // observation, whichever fact the move changed (the published moves check only their
  // own fact, so with 2^N observation values most transforms ignored what was just seen).
  switch (last_action) {
    case kPerceive: return observe_workspace(s, rng) == last_obs;
    case kInspectInventory: return observe_inventory(s, rng) == last_obs;
    case kInspectType: return observe_type(s, rng) == last_obs;
    default: {
      // A lost box: the particle's delivery must have lost it too (out of stock, and
      // not delivered), so the belief stops counting on the part.
      if (last_obs != kBringLost) return true;
      const uint32_t b = bit(bring_part(last_action));
      return !(s.stocked & b) && !(s.inv_delivered & b);
    }
  }
}

int AgrModel::max_worker_decisions(int action) const {
  if (!timed_) return 1;  // worker_step: at most one activity ends or starts
  const auto kind = static_cast<size_t>(std::min(action, static_cast<int>(kFirstBring)));
  return decisions_whole_[kind] + (decisions_frac_[kind] > 0.0 ? 1 : 0);
}

bool AgrModel::may_explain(const State& s, int last_action, uint64_t last_obs) const {
  if (!d_.rules.explain_last_observation) return true;  // moves that check nothing accept
  if (last_action != kPerceive && last_action != kInspectInventory) return true;
  // The regenerated reading is the stepped, moved state's mask with at most one bit
  // flipped (noisy_bits). A worker decision moves one part between inventory and hotel,
  // a local move one more, so a mask further than that from the reading cannot match.
  const uint32_t truth = last_action == kPerceive ? s.assembled : s.available;
  const int apart = __builtin_popcount((decode(last_obs) ^ truth) & all_);
  return apart <= max_worker_decisions(last_action) + 2;
}

bool AgrModel::perturb(State& s, int last_action, uint64_t last_obs, Rng& rng) const {
  const auto n = static_cast<uint32_t>(n_);
  switch (rng.below(3)) {
    case 0: {  // the inventory holds, or lacks, one more part than we thought
      const int p = static_cast<int>(rng.below(n));
      s.available ^= bit(p);
      s.inv_flipped ^= bit(p);  // P(empty) → 1 − P(empty)
      if (last_action == kFirstBring + p && last_obs == 1 && !(s.available & bit(p))) return false;
      if (last_action == kInspectInventory) return observe_inventory(s, rng) == last_obs;
      return true;
    }
    case 1: {  // one part more, or less, is on the hotel
      const int p = static_cast<int>(rng.below(n));
      s.assembled ^= bit(p);
      if (last_action == kPerceive) return observe_workspace(s, rng) == last_obs;
      return true;
    }
    default: {  // the worker builds another type
      s.type = static_cast<uint8_t>(rng.below(static_cast<uint32_t>(k_)));
      if (last_action == kInspectType) return observe_type(s, rng) == last_obs;
      return true;
    }
  }
}

double AgrModel::potential_of(bool complete, bool type_reliable, int needed, int unreliable) const {
  const auto& sh = d_.shaping;
  double phi = complete ? sh.goal : sh.uncertain;
  phi += sh.not_goal * needed;
  phi += type_reliable ? 0.0 : sh.uncertain;
  phi += sh.uncertain * unreliable;
  return phi;
}

double AgrModel::shaping_delta(const Probe& before, const Outcome& after, int action) const {
  // Without rule published_delta, Δ is the exact potential difference Φ(s') − Φ(s), which is
  // potential-based shaping proper and so cannot change which policy is optimal. The
  // published Δ is not: it pays for delivering a needed part but never charges for the
  // worker's failure that made it needed, so it rewards letting the worker fail, and it
  // ignores the P(empty) reset of a delivery, so that delivering and re-inspecting
  // earns the inventory bonus again and again.
  if (!d_.rules.published_delta) return potential(after) - before.phi;
  // Rule published_delta (quirk, spec §8): Δ ignores new `needed` flags and the
  // P(empty) reset of a delivery.
  const auto& sh = d_.shaping;
  double delta = 0.0;
  if (after.activity == Activity::None && after.result == WorkerResult::Done) delta += sh.done_bonus;
  const int part = bring_part(action);
  if (part >= 0 && (before.needed & bit(part))) delta += sh.needed_bonus;
  if (action == kInspectType)
    delta += sh.uncertain * (static_cast<int>(!after.type_reliable) - static_cast<int>(!before.type_reliable));
  if (action == kInspectInventory)
    delta += sh.uncertain * (unreliable_containers(after.inv_reliable) - before.inv_unreliable);
  return delta;
}

int AgrModel::pgs_actions(const State& s, uint32_t active_parts, int* out) const {
  int count = 0;
  out[count++] = kPerceive;
  if (!s.type_assumed) out[count++] = kInspectType;
  out[count++] = kInspectInventory;
  for (uint32_t m = active_parts & s.stocked & all_; m; m &= m - 1)
    out[count++] = kFirstBring + __builtin_ctz(m);
  return count;
}

int AgrModel::rollout_policy_per_trial(const State& s, uint32_t active_parts, Rng& rng) const {
  std::array<RolloutTrial, kMaxParts + kFirstBring> trials;  // filled up to `count`
  std::array<int, kMaxParts + kFirstBring> actions;  // filled up to `candidates`
  const int candidates = pgs_actions(s, active_parts, actions.data());
  const int count = timed_ ? timed_trials(s, actions.data(), candidates, rng, trials.data(), true, nullptr)
                           : rollout_trials(s, active_parts, rng, trials.data());
  // The maximiser, ties uniformly at random: the best score and how many trials reach
  // it, then one draw among those (one random number per step instead of one per tie).
  double best = -std::numeric_limits<double>::infinity();
  uint32_t ties = 0;
  for (int i = 0; i < count; ++i) {
    const double score = trials[static_cast<size_t>(i)].score;
    if (score > best) {
      best = score;
      ties = 1;
    } else if (score == best) {
      ++ties;
    }
  }
  if (ties == 0) return trials[0].action;  // every score NaN: the first candidate
  uint32_t pick = ties == 1 ? 0 : rng.below(ties);
  for (int i = 0; i < count; ++i)
    if (trials[static_cast<size_t>(i)].score == best && pick-- == 0) return trials[static_cast<size_t>(i)].action;
  return trials[0].action;
}

int AgrModel::rollout_policy(const State& s, uint32_t active_parts, Rng& rng) const {
  // Groups need scores that do not depend on which part a delivery brings beyond the
  // group's attributes: the exact Δ (the published Δ also reads `needed` before the step).
  if (!timed_ || d_.rules.published_delta) return rollout_policy_per_trial(s, active_parts, rng);
  std::array<int, kMaxParts + kFirstBring> actions;  // filled up to `candidates`
  const int candidates = pgs_actions(s, active_parts, actions.data());
  PolicyTrials t;
  t.num_looks = timed_trials(s, actions.data(), candidates, rng, t.looks.data(), true, &t);
  // As rollout_policy_per_trial: the candidates in pgs_actions order are the looks,
  // then the deliveries by ascending part, so the k-th tied trial is the same action.
  double best = -std::numeric_limits<double>::infinity();
  uint32_t ties = 0;
  for (int i = 0; i < t.num_looks; ++i) {
    const double score = t.looks[static_cast<size_t>(i)].score;
    if (score > best) {
      best = score;
      ties = 1;
    } else if (score == best) {
      ++ties;
    }
  }
  for (int g = 0; g < t.num_groups; ++g) {
    const DeliveryGroup& group = t.groups[static_cast<size_t>(g)];
    const auto size = static_cast<uint32_t>(__builtin_popcount(group.parts));
    if (group.score > best) {
      best = group.score;
      ties = size;
    } else if (group.score == best) {
      ties += size;
    }
  }
  if (ties == 0) return t.looks[0].action;  // every score NaN: the first candidate
  uint32_t pick = ties == 1 ? 0 : rng.below(ties);
  for (int i = 0; i < t.num_looks; ++i)
    if (t.looks[static_cast<size_t>(i)].score == best && pick-- == 0) return t.looks[static_cast<size_t>(i)].action;
  uint32_t tied = 0;
  for (int g = 0; g < t.num_groups; ++g)
    if (t.groups[static_cast<size_t>(g)].score == best) tied |= t.groups[static_cast<size_t>(g)].parts;
  return kFirstBring + nth_bit(tied, pick);
}

int AgrModel::rollout_trials(const State& s, uint32_t active_parts, Rng& rng, RolloutTrial* out) const {
  std::array<int, kMaxParts + kFirstBring> actions;  // filled up to `count`
  const int count = pgs_actions(s, active_parts, actions.data());
  if (timed_) return timed_trials(s, actions.data(), count, rng, out, false, nullptr);
  // The published chain: the worker moves after the robot, so a delivery changes what
  // the worker does in the same step; every trial is a step of a copy of its own.
  const Probe before = probe(s);
  for (int i = 0; i < count; ++i) {
    const int a = actions[static_cast<size_t>(i)];
    State trial = s;
    const StepResult r = step(trial, a, rng);
    out[i] = {a, pgs_score(before, trial, a, r.reward)};
  }
  return count;
}

bool AgrModel::rollout_trials(const State& s, uint32_t active_parts, Rng& rng, PolicyTrials& out) const {
  if (!timed_ || d_.rules.published_delta) return false;
  std::array<int, kMaxParts + kFirstBring> actions;  // filled up to `count`
  const int count = pgs_actions(s, active_parts, actions.data());
  out.num_groups = 0;
  out.num_looks = timed_trials(s, actions.data(), count, rng, out.looks.data(), false, &out);
  return true;
}

int AgrModel::timed_trials(const State& s, const int* actions, int count, Rng& rng,
                           RolloutTrial* out, bool prune, PolicyTrials* grouped) const {
  // In the timed model a look observes the state before the worker moves and changes
  // only the estimates, which the worker never reads; a delivery arrives after the
  // worker's decisions during the trip. So the worker's decisions do not depend on
  // which look or which part it is: one sample of them per duration serves every
  // trial of that duration (common random numbers; each trial's score keeps the
  // distribution of a trial stepped on a copy of its own). The trials then add their
  // own effect on the few bits the score reads (Outcome), without copying the state.
  // tests/native/test_rollout_trials.py checks the scores against stepped copies.
  const Probe before = probe(s);
  const auto& rw = d_.rewards;
  // Rule own_effect_rollouts (exact Δ only): every trial is scored by what the robot's
  // action itself earns and changes, r + α_PGS·(Φ(after) − Φ(the worker moved alone)),
  // not by the worker's moves during it. Those are the same whatever the robot does,
  // but a look's trial counts 2 s of them and a delivery's 39 s: while the worker
  // progresses (assemblies, completion and Φ's goal bonus) a delivery of a part already
  // mounted then outscored every look, and the rollouts brought such parts again and
  // again (README, "The assistance scenario").
  const bool own_effect = d_.rules.own_effect_rollouts && !d_.rules.published_delta;
  struct WorkerSample {
    int decisions;  // -1: not drawn yet
    Outcome outcome;
    double reward;
  };
  // By action kind: perceive, type, inventory, bring; only `decisions` is read before
  // a sample is drawn, so the rest stays uninitialised (this runs at every rollout step).
  std::array<WorkerSample, 4> samples;
  for (auto& w : samples) w.decisions = -1;
  // The state at the delivery's arrival, in raw storage: a default State would be
  // zeroed on every call (a State is ~250 bytes).
  alignas(State) unsigned char trip_storage[sizeof(State)], look_storage[sizeof(State)];
  const State* trip = &s;
  auto sample_for = [&](int action) -> const WorkerSample& {
    const auto kind = static_cast<size_t>(std::min(action, static_cast<int>(kFirstBring)));
    // A look shares the sample of an earlier look of the same duration.
    for (size_t k = 0; k < kind && kind < kFirstBring; ++k) {
      if (samples[k].decisions >= 0 && decisions_whole_[k] == decisions_whole_[kind] &&
          decisions_frac_[k] == decisions_frac_[kind])
        return samples[k];
    }
    WorkerSample& w = samples[kind];
    if (w.decisions >= 0) return w;
    if (own_effect && kind < kFirstBring) {
      // Rule own_effect_rollouts: a look is scored by its own effect only, so the
      // worker's moves during it are not drawn (they would be left out of the score).
      w.decisions = 0;
      w.reward = 0.0;
      w.outcome = outcome(s);
      return w;
    }
    w.decisions = s.complete ? 0 : worker_decisions(action, rng);
    w.reward = 0.0;
    if (w.decisions == 0 && !s.complete) {
      w.outcome = outcome(s);
      return w;
    }
    // The worker moves on a copy: for a delivery the copy is the state at its arrival.
    State* moved = new (kind == kFirstBring ? trip_storage : look_storage) State(s);  // trivially copyable
    StepResult r;
    advance_worker_by(*moved, w.decisions, r, rng);
    w.outcome = outcome(*moved);
    w.reward = r.reward;
    if (kind == kFirstBring) trip = moved;
    return w;
  };
  // The rollout policy's deliveries by groups of equal score (see PolicyTrials): each
  // delivery's draws as below, in the same order; the score of a group from one of its
  // parts, with the same arithmetic as the per-trial loop.
  auto group_deliveries = [&](const Probe& probe_before, const Outcome& trip_outcome, double trip_reward,
                              const BringRewards& arrival, uint32_t brings, Rng& r, PolicyTrials& g) {
    const bool sure = d_.bring_success >= 1.0;
    uint32_t nothing = 0, arrived = 0;
    for (uint32_t m = brings; m; m &= m - 1) {
      const uint32_t b = m & (0u - m);
      if (d_.bring_lost > 0.0 && r.chance(t_bring_lost_)) {
        nothing |= b;  // the box was lost
      } else if (sure || r.chance(t_bring_success_)) {
        arrived |= b;
      } else {
        nothing |= b;  // the trip failed
      }
    }
    g.num_groups = 0;
    if (nothing) {
      double reward = trip_reward;
      reward += rw.bring_failed;
      const int a = kFirstBring + __builtin_ctz(nothing);
      g.groups[static_cast<size_t>(g.num_groups++)] = {pgs_score(probe_before, trip_outcome, a, reward), nothing};
    }
    const uint32_t changed = changed_by_delivery(trip_outcome.inv_reliable);
    for (uint32_t left = arrived; left;) {
      const int part = __builtin_ctz(left);
      const uint32_t b = bit(part);
      const uint32_t same = same_bits(left, b, arrival.needed, arrival.anticipated, arrival.unused,
                                      trip_outcome.needed, changed);
      left &= ~same;
      Outcome o = trip_outcome;
      double reward = trip_reward;
      reward += arrival.of(part);
      o.needed &= ~b;
      o.inv_reliable = delivered_reliable(o.inv_reliable, part);
      g.groups[static_cast<size_t>(g.num_groups++)] = {pgs_score(probe_before, o, kFirstBring + part, reward), same};
    }
  };
  // Every delivery trial shares the trip; what a delivery is worth at its arrival is
  // read from bit masks of that state (BringRewards), set up with the first one.
  BringRewards arrival_rewards{};
  Probe trip_probe = before;
  bool arrival_known = false;
  const bool always_arrives = d_.bring_success >= 1.0;  // no draw for a sure success
  double best_look = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    const int a = actions[i];
    if (a >= kFirstBring && !arrival_known) {
      // The looks come first (pgs_actions order) and have been scored. When no delivery
      // can beat the best of them whatever the trip brings (delivery_bound), the policy
      // cannot choose one: the trip is not sampled and the deliveries are left out.
      uint32_t brings = 0;
      for (int j = i; j < count; ++j) brings |= bit(actions[j] - kFirstBring);
      if (prune && bound_of_deliveries(s, brings) < best_look) return i;

      const WorkerSample& w = sample_for(a);
      arrival_rewards = bring_rewards(*trip);  // s itself when the trip had no decisions
      arrival_known = true;
      if (own_effect) {  // the deliveries' Φ from the state the worker left at the arrival
        trip_probe = before;
        trip_probe.phi = potential(w.outcome);
      }
      if (grouped) {
        group_deliveries(own_effect ? trip_probe : before, w.outcome, own_effect ? 0.0 : w.reward,
                         arrival_rewards, brings, rng, *grouped);
        return i;
      }
    }
    const WorkerSample& w = sample_for(a);
    Outcome o = w.outcome;
    double reward = own_effect ? 0.0 : w.reward;
    if (a == kPerceive) {
      // Φ and Δ do not read the PERCEIVE estimates (Outcome has none), so the look's
      // observation and update change nothing the score sees.
      reward += rw.perceive;
    } else if (a == kInspectInventory) {
      reward += rw.inspect_inventory;
      const uint64_t obs = observe_inventory(s, rng);
      o.inv_reliable = inventory_reliable_after(s, decode(obs));
    } else if (a == kInspectType) {
      const uint64_t obs = observe_type(s, rng);
      reward += obs == 0 ? rw.inspect_type_ambiguous : rw.inspect_type;
      if (obs != 0) {
        auto hits = s.type_hits;
        const auto t = static_cast<size_t>(obs - 1);
        if (hits[t] < std::numeric_limits<uint16_t>::max()) ++hits[t];
        const int answers = std::min<int>(s.type_answers + 1, std::numeric_limits<uint16_t>::max());
        uint8_t believed = 0;
        type_estimate(hits, answers, s.type_prior, o.type_reliable, believed);
      }
    } else {
      const int part = a - kFirstBring;
      if (d_.bring_lost > 0.0 && rng.chance(t_bring_lost_)) {
        reward += rw.bring_failed;  // the box was lost: nothing delivered (see bring)
      } else if (always_arrives || rng.chance(t_bring_success_)) {
        reward += arrival_rewards.of(part);
        o.needed &= ~bit(part);
        o.inv_reliable = delivered_reliable(o.inv_reliable, part);
      } else {
        reward += rw.bring_failed;
      }
    }
    out[i] = {a, pgs_score(own_effect && a >= kFirstBring ? trip_probe : before, o, a, reward)};
    if (a < kFirstBring) best_look = std::max(best_look, out[i].score);
  }
  return count;
}

double AgrModel::delivery_bound(const State& s, uint32_t active_parts) const {
  if (!timed_) return std::numeric_limits<double>::infinity();
  const uint32_t brings = active_parts & s.stocked & all_;  // pgs_actions' deliveries
  if (brings == 0) return -std::numeric_limits<double>::infinity();
  return bound_of_deliveries(s, brings);
}

double AgrModel::bound_of_deliveries(const State& s, uint32_t brings) const {
  constexpr double kNoBound = std::numeric_limits<double>::infinity();
  const auto& rw = d_.rewards;
  const auto& sh = d_.shaping;
  // The bound below holds for the exact Δ of reward-aware rollouts with the usual signs
  // (a failure costs, a needed part lowers Φ, shaping adds); otherwise no pruning.
  if (d_.rules.published_delta || !d_.rules.reward_aware_rollouts || s.complete ||
      rw.assemble_failed > 0.0 || sh.not_goal > 0.0 || sh.weight < 0.0)
    return kNoBound;
  // The worker during the trip: at most `decisions` decisions (whole part, plus one
  // with the fractional part). Each assembly takes a part at hand, and parts come to
  // hand during a trip only by removing a mounted one (a decision of its own), so at
  // most min(d, (A + d) / 2) assemblies with A parts at hand (none without parts at
  // hand or wrong parts to remove). Completion needs every part of the true type
  // mounted or at hand already (no delivery arrives during the trip).
  const int decisions = decisions_whole_[kFirstBring] + (decisions_frac_[kFirstBring] > 0.0 ? 1 : 0);
  const uint32_t required = type_mask_[s.type];
  const uint32_t wrong = s.assembled & ~required;
  const int at_hand = __builtin_popcount(s.available & all_);
  int assemblies = 0;
  if (at_hand > 0 || wrong != 0) assemblies = at_hand >= decisions ? decisions : (at_hand + decisions) / 2;
  const bool can_complete = (required & ~(s.assembled | s.available)) == 0;
  const double worker = assemblies * std::max(rw.assemble_ok, 0.0) + (can_complete ? std::max(rw.complete, 0.0) : 0.0);
  // Φ after the trip: `needed` only grows and the reliabilities do not change, so Φ
  // rises only by completing.
  const double trip_phi = can_complete ? std::max(0.0, sh.goal - sh.uncertain) : 0.0;
  // A part at hand or mounted before the trip never becomes needed during it (a
  // mounted part leaves the hotel only for the hand).
  const uint32_t may_be_needed = s.needed | (~s.available & ~s.assembled);
  uint32_t informable = s.inv_reliable & s.asm_reliable & all_;
  informable &= ~specific_ | type_informed_parts(s);
  const double informed_best = std::max({rw.bring_needed, rw.bring_anticipated, rw.bring_uninformed});
  double best = -std::numeric_limits<double>::infinity();
  if (d_.bring_lost > 0.0 || d_.bring_success < 1.0) best = rw.bring_failed;  // nothing delivered
  const int unreliable = unreliable_containers(s.inv_reliable);
  // Each delivery's bound depends on four bits of its part (informable, used by the
  // true type, possibly needed, its container's reliability changed by the delivery):
  // one evaluation per group of parts that share them, the same arithmetic as per part.
  const uint32_t changed = changed_by_delivery(s.inv_reliable);
  for (uint32_t left = brings & all_; left;) {
    const int part = __builtin_ctz(left);
    const uint32_t b = bit(part);
    left &= ~same_bits(left, b, informable, required, may_be_needed, changed);
    double reward = (informable & b) ? informed_best : rw.bring_uninformed;
    if (!(required & b)) reward += rw.bring_unused;
    const int unreliable_after = unreliable_containers(delivered_reliable(s.inv_reliable, part));
    const double phi = ((may_be_needed & b) ? -sh.not_goal : 0.0) + sh.uncertain * (unreliable_after - unreliable);
    best = std::max(best, reward + sh.weight * phi);
  }
  // Rule own_effect_rollouts: a delivery's score leaves the worker's moves out.
  const double bound = d_.rules.own_effect_rollouts ? best : worker + sh.weight * trip_phi + best;
  // A margin for rounding: the scores are sums of the same terms in another order.
  return bound + 1e-9 * (1.0 + std::fabs(bound));
}

double AgrModel::p_type(const State& s, int t) const {
  std::array<double, kMaxTypes> logl{};
  const double top = type_log_likelihoods(s, logl);
  if (!std::isfinite(top)) return 1.0 / k_;  // undefined estimate: shown as uniform
  double total = 0.0;
  for (int u = 0; u < k_; ++u) total += std::exp(logl[static_cast<size_t>(u)] - top);
  return std::exp(logl[static_cast<size_t>(t)] - top) / total;
}

double AgrModel::p_assembled(const State& s, int p) const {
  double la, lna;
  assembled_log_likelihoods(s, p, la, lna);
  return 1.0 / (1.0 + std::exp(lna - la));
}

double AgrModel::p_empty(const State& s, int p) const {
  const uint32_t b = bit(p);
  double value;
  if (s.inv_delivered & b) {
    value = 0.0;
  } else {
    const int e = s.inv_evidence[static_cast<size_t>(p)];
    if (d_.accuracy >= 1.0) {
      value = e > 0 ? 0.0 : (e < 0 ? 1.0 : 0.5);
    } else {
      // L_E / (L_E + L_NE) with L_E / L_NE = ((1 − α) / α)^e.
      value = 1.0 / (1.0 + std::exp(-e * (log_miss_ - log_alpha_)));
    }
  }
  return (s.inv_flipped & b) ? 1.0 - value : value;
}

EstimateSummary AgrModel::estimates(const State& s) const {
  EstimateSummary out;
  for (int t = 0; t < k_; ++t) out.p_type.push_back(p_type(s, t));
  for (int p = 0; p < n_; ++p) {
    out.p_assembled.push_back(p_assembled(s, p));
    out.p_empty.push_back(p_empty(s, p));
  }
  out.type_assumed = s.type_assumed;
  return out;
}

}  // namespace agr
