// C++ checks of the native core without Python, for the AddressSanitizer + UBSan build
// (`make native-sanitize`, run in CI): the search on both models, on one and several
// threads, with subtree reuse, IRE and the stop request, and every model entry point
// the search uses. The behaviour is tested in tests/native (Python); here the point is
// that the same paths run clean under the sanitizers.
#include <algorithm>
#include <array>
#include <limits>
#include <atomic>
#include <cmath>
#include <string>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/episodes.hpp"
#include "agr/exact_belief.hpp"
#include "agr/pomcp.hpp"
#include "agr/rocksample.hpp"
#include "workshop_fixture.hpp"

using namespace agr;

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "FAILED: %s\n", what);
    ++failures;
  }
}

SearchParams rage(int threads, bool ire = false) {
  SearchParams p;
  p.shaping = p.pgs_rollouts = true;
  p.threads = threads;
  p.ire = ire;
  p.reuse = true;
  return p;
}

// Plan, act and update along one episode; returns the actions taken.
template <class D>
std::vector<int> episode(const D& model, SearchParams params, uint64_t seed, long sims, int steps) {
  Pomcp<D> planner(model, params, seed);
  planner.reset(sims);
  Rng env(seed + 7);
  typename D::State world;
  model.sample_initial(world, env);
  std::vector<int> actions;
  for (int t = 0; t < steps; ++t) {
    Diagnostics d;
    const int action = planner.plan(sims, 0.0, &d);
    long visits = 0;
    for (const auto& a : d.actions) visits += a.visits;
    check(visits == d.simulations + d.reused_visits, "root visits = simulations + reused");
    actions.push_back(action);
    const StepResult r = model.step(world, action, env);
    if (r.terminal || !planner.update(action, r.observation)) break;
  }
  return actions;
}

void test_models_and_threads() {
  const AgrModel workshop(tools::workshop_description());
  const AgrModel small(tools::small_hotel_description());
  for (int threads : {1, 2, 3}) {
    const auto a = episode(workshop, rage(threads), 11, 600, 6);
    check(a == episode(workshop, rage(threads), 11, 600, 6), "workshop: seeded search repeats");
    episode(small, rage(threads, true), 12, 400, 8);  // IRE on the published model
    SearchParams pomcp;
    pomcp.threads = threads;
    pomcp.reuse = false;
    episode(small, pomcp, 13, 400, 8);
  }
  const RockSample rocks(7, 8, 20.0, 0);
  SearchParams p;
  p.exploration = 20.0;
  p.max_depth = 90;
  p.threads = 2;
  episode(rocks, p, 14, 300, 5);
}

void test_stop_request() {
  const AgrModel workshop(tools::workshop_description());
  Pomcp<AgrModel> planner(workshop, rage(2), 5);
  planner.reset(500);
  Diagnostics d;
  std::thread worker([&] { planner.plan(0, 60.0, &d); });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  planner.stop();
  worker.join();
  check(d.stopped && d.simulations > 0, "a stop request ends a parallel search");
}

void test_model_entry_points() {
  const AgrModel workshop(tools::workshop_description());
  Rng rng(3);
  std::array<RolloutTrial, kMaxParts + kFirstBring> trials{};
  for (int e = 0; e < 200; ++e) {
    AgrState s;
    workshop.sample_initial(s, rng);
    for (int t = 0; t < 60; ++t) {
      const int n = workshop.rollout_trials(s, workshop.part_mask(), rng, trials.data());
      check(n >= 2, "rollout trials: looks are always candidates");
      const int a = workshop.rollout_policy(s, workshop.part_mask(), rng);
      AgrState moved = s;
      const StepResult r = workshop.step(moved, a, rng);
      workshop.local_move(moved, a, r.observation, rng);
      (void)workshop.estimates(moved);
      s = moved;
      if (r.terminal) break;
    }
  }
  const PolicyStats stats = evaluate_fixed_policy(AgrModel(tools::small_hotel_description()),
                                                  FixedPolicy::Scripted, 2000, 1, 100, true);
  check(stats.episodes == 2000, "fixed policy evaluation runs");
}

// The fast paths of the rollouts against the plain loops they replace: the k-th set bit
// (a binary search on popcounts) and the containers' counts after an inventory answer
// (eight at a time with SSE2, saturating at the int16 range).
void test_fast_paths() {
  Rng rng(21);
  for (int i = 0; i < 20000; ++i) {
    const auto m = static_cast<uint32_t>(rng.next()) | 1u;
    const auto k = rng.below(static_cast<uint32_t>(__builtin_popcount(m)));
    uint32_t plain = m;
    for (uint32_t j = 0; j < k; ++j) plain &= plain - 1;
    check(nth_bit(m, k) == __builtin_ctz(plain), "nth_bit: the k-th set bit");
  }
  for (int parts : {5, 8, 9, 16, 17, 32}) {
    HotelDescription d = tools::workshop_description();
    d.part_names.resize(static_cast<size_t>(parts));
    for (int p = 8; p < parts; ++p) d.part_names[static_cast<size_t>(p)] = "extra" + std::to_string(p);
    if (parts < 8) {
      d.types = {{0, 1}, {0, 2}};
      d.storage_parts = {0, 1, 2};
    }
    const AgrModel model(d);
    const int threshold = [&] {
      // The smallest net count that passes the entropy test (as the model derives it).
      for (int k = 1; k < 4096; ++k) {
        const double le = std::pow(1.0 - d.accuracy, k), lne = std::pow(d.accuracy, k);
        if (model.entropy_reliable(le / (le + lne))) return k;
      }
      return 0;
    }();
    const int16_t extremes[] = {-32768, -32767, -3, -2, -1, 0, 1, 2, 3, 32766, 32767};
    for (int trial = 0; trial < 3000; ++trial) {
      AgrState s;
      model.sample_initial(s, rng);
      for (int p = 0; p < parts; ++p)
        s.inv_evidence[static_cast<size_t>(p)] =
            trial % 3 == 0 ? extremes[rng.below(11)] : static_cast<int16_t>(static_cast<int>(rng.below(9)) - 4);
      const auto seen = static_cast<uint32_t>(rng.next()) & model.part_mask();
      AgrState expected = s;
      uint32_t reliable = 0;
      for (int p = 0; p < parts; ++p) {
        auto& e = expected.inv_evidence[static_cast<size_t>(p)];
        const int next = std::clamp(e + (((seen >> p) & 1u) ? 1 : -1), -32768, 32767);
        e = static_cast<int16_t>(next);
        if (threshold > 0 && std::abs(next) >= threshold) reliable |= 1u << p;
      }
      model.update_inventory(s, model.encode(seen));
      check(s.inv_evidence == expected.inv_evidence, "inventory answer: every container's count");
      check(s.inv_reliable == reliable, "inventory answer: the reliable containers");
    }
  }
}

}  // namespace

// The rollout policy scores the deliveries by groups of equal score; against the same
// policy over every trial one by one it must choose the same action and draw the same
// random numbers, on states met along rollouts, with lost boxes and failed trips too,
// with and without the delivery bound's pruning (IRE's active parts).
void test_grouped_policy() {
  for (int variant = 0; variant < 3; ++variant) {
    HotelDescription d = tools::workshop_description();
    if (variant >= 1) d.bring_lost = 0.05;
    if (variant >= 2) d.bring_success = 0.8;
    const AgrModel model(d);
    Rng rng(40 + static_cast<uint64_t>(variant));
    long steps = 0, same = 0, deliveries = 0;
    for (int e = 0; e < 300; ++e) {
      AgrState s;
      model.sample_initial(s, rng);
      const uint32_t active = e % 3 == 0 ? model.part_mask() & 0x5Au : model.part_mask();
      for (int t = 0; t < 120; ++t) {
        Rng a = rng, b = rng;
        const int grouped = model.rollout_policy(s, active, a);
        const int plain = model.rollout_policy_per_trial(s, active, b);
        ++steps;
        if (grouped == plain && a.next() == b.next()) ++same;
        if (grouped >= kFirstBring) ++deliveries;
        const int action = model.rollout_policy(s, active, rng);
        if (model.step(s, action, rng).terminal) break;
      }
    }
    check(same == steps, "grouped rollout policy: the same choices and draws as per trial");
    // Every delivery's score in its group is the score of its own trial, exactly.
    long scored = 0, exact = 0;
    for (int e = 0; e < 200; ++e) {
      AgrState s;
      model.sample_initial(s, rng);
      for (int t = 0; t < 60; ++t) {
        Rng a = rng, b = rng;
        PolicyTrials grouped;
        std::array<RolloutTrial, kMaxParts + kFirstBring> plain{};
        check(model.rollout_trials(s, model.part_mask(), a, grouped), "groups apply to the workshop");
        const int n = model.rollout_trials(s, model.part_mask(), b, plain.data());
        for (int i = 0; i < n; ++i) {
          const RolloutTrial& trial = plain[static_cast<size_t>(i)];
          double score = std::numeric_limits<double>::quiet_NaN();
          if (i < grouped.num_looks) score = grouped.looks[static_cast<size_t>(i)].score;
          for (int g = 0; g < grouped.num_groups && trial.action >= kFirstBring; ++g)
            if (grouped.groups[static_cast<size_t>(g)].parts & (1u << (trial.action - kFirstBring)))
              score = grouped.groups[static_cast<size_t>(g)].score;
          ++scored;
          if (score == trial.score) ++exact;
        }
        if (a.next() != b.next()) exact = -1;
        const int action = model.rollout_policy(s, model.part_mask(), rng);
        if (model.step(s, action, rng).terminal) break;
      }
    }
    check(scored > 0 && exact == scored, "grouped trials: every delivery scores as its own trial");
    check(deliveries > 0, "grouped rollout policy: the test meets deliveries");
  }
}

// The exact belief's lazy inventory bits (split, flip sets, the robust look, the cap
// inside a step) against the eager enumeration, on the timed workshop and the
// published chain.
void test_exact_belief() {
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (std::fabs(a[i] - b[i]) > 1e-12) return false;
    return true;
  };
  for (const HotelDescription& d : {tools::workshop_description(), tools::small_hotel_description()}) {
    const AgrModel model(d);
    check(ExactBelief::supported(model), "exact belief: the fixtures are supported");
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      ExactBelief lazy(model, ExactBelief::kMaxJointStates, 0.0, true);
      ExactBelief eager(model, ExactBelief::kMaxJointStates, 0.0, false);
      ExactBelief capped(model, 64, 1e-13, true);
      Rng rng(seed), pick(seed + 100);
      AgrState truth;
      model.sample_initial(truth, rng);
      bool ok = true;
      for (int t = 0; t < 20; ++t) {
        const int r = static_cast<int>(pick.below(10));
        const int action = r < 4   ? kPerceive
                           : r < 6 ? kInspectInventory
                           : r < 8 ? kInspectType
                                   : kFirstBring + static_cast<int>(pick.below(static_cast<uint32_t>(model.num_parts())));
        const StepResult step = model.step(truth, action, rng);
        if (step.terminal) break;
        lazy.update(action, step.observation);
        eager.update(action, step.observation);
        capped.update(action, step.observation);
        ok = ok && same(lazy.p_type(), eager.p_type()) && same(lazy.p_empty(), eager.p_empty()) &&
             same(lazy.p_assembled(), eager.p_assembled()) && same(lazy.p_needed(), eager.p_needed());
        ok = ok && capped.size() <= 64;
      }
      check(ok, "exact belief: lazy and eager marginals agree, the cap holds");
      std::vector<AgrState> roots;
      capped.sample(100, rng, roots);
      check(roots.size() == 100, "exact belief: samples from a capped belief");
    }
    // A look no world explains (every part seen at hand right after a look saw none):
    // the robust fallback, with unknown bits on the published chain's first steps.
    ExactBelief lazy(model);
    lazy.update(kPerceive, model.encode(0));
    lazy.update(kInspectInventory, model.encode(0));
    const bool explained = lazy.update(kInspectInventory, model.encode(model.part_mask()));
    check(!explained && lazy.size() > 0, "exact belief: an unexplained look keeps a belief");
  }
}

int main() {
  test_exact_belief();
  test_fast_paths();
  test_models_and_threads();
  test_stop_request();
  test_model_entry_points();
  test_grouped_policy();
  if (failures) {
    std::fprintf(stderr, "%d check(s) failed\n", failures);
    return 1;
  }
  std::printf("native core checks passed\n");
  return 0;
}
