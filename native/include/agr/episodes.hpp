// Whole episodes run natively: a planner (or a fixed policy) against a simulated
// environment drawn from the same model. Used by the benchmarks and the statistical
// tests, so that thousands of episodes never cross into Python.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/pomcp.hpp"

namespace agr {

struct EpisodeResult {
  double discounted_return = 0.0;
  double undiscounted_return = 0.0;
  int steps = 0;
  bool terminated = false;
  bool ran_out_of_particles = false;
  double seconds = 0.0;
  long simulations = 0;
};

// Seeds of the environment and of the agent are derived from one episode seed.
inline uint64_t environment_seed(uint64_t seed) { return seed * 0x9E3779B97F4A7C15ull + 1; }
inline uint64_t agent_seed(uint64_t seed) { return seed * 0xD1B54A32D192ED03ull + 2; }

template <class D>
EpisodeResult run_planner_episode(const D& domain, const SearchParams& params, long simulations,
                                  double time_limit, uint64_t seed, int max_steps) {
  const auto start = std::chrono::steady_clock::now();
  Rng env_rng(environment_seed(seed));
  typename D::State world;
  domain.sample_initial(world, env_rng);
  Pomcp<D> planner(domain, params, agent_seed(seed));
  planner.reset(simulations > 0 ? simulations : 1024);
  EpisodeResult out;
  double discount = 1.0;
  Diagnostics diag;
  for (int t = 0; t < max_steps; ++t) {
    const int action = planner.plan(simulations, time_limit, &diag);
    out.simulations += diag.simulations;
    const StepResult r = domain.step(world, action, env_rng);
    out.discounted_return += discount * r.reward;
    out.undiscounted_return += r.reward;
    discount *= domain.discount(action);
    ++out.steps;
    if (r.terminal) {
      out.terminated = true;
      break;
    }
    if (!planner.update(action, r.observation)) out.ran_out_of_particles = true;
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

// Fixed policies of the spec's model checks (§10).
enum class FixedPolicy { Random, Scripted, PerceiveOnly, BringOnly };

inline FixedPolicy parse_policy(const std::string& name) {
  if (name == "random") return FixedPolicy::Random;
  if (name == "scripted") return FixedPolicy::Scripted;
  if (name == "perceive") return FixedPolicy::PerceiveOnly;
  if (name == "bring") return FixedPolicy::BringOnly;
  throw std::invalid_argument("policy: unknown policy '" + name +
                              "' (known: random, scripted, perceive, bring)");
}

inline int fixed_action(FixedPolicy policy, const AgrModel& model, int t, Rng& rng) {
  const auto parts = static_cast<uint32_t>(model.num_parts());
  switch (policy) {
    case FixedPolicy::Random:
      return static_cast<int>(rng.below(static_cast<uint32_t>(model.num_actions())));
    case FixedPolicy::PerceiveOnly:
      return kPerceive;
    case FixedPolicy::BringOnly:
      return kFirstBring + static_cast<int>(rng.below(parts));
    case FixedPolicy::Scripted:
      switch (t % 4) {
        case 0: return kInspectInventory;
        case 1: return kPerceive;
        case 2: return kInspectType;
        default: return kFirstBring + static_cast<int>(rng.below(parts));
      }
  }
  return kPerceive;
}

struct PolicyStats {
  long episodes = 0;
  double mean = 0.0;
  double standard_error = 0.0;
  double mean_length = 0.0;
  double terminated_fraction = 0.0;
};

// Mean discounted return of a fixed policy; `shaped` adds RAGE's shaping term
// (weight from the model) to every reward, as the spec's shaped rows do.
inline PolicyStats evaluate_fixed_policy(const AgrModel& model, FixedPolicy policy, long episodes,
                                         uint64_t seed, int max_steps, bool shaped) {
  if (episodes < 1) throw std::invalid_argument("episodes: must be at least 1");
  Rng rng(seed);
  double sum = 0.0, sum_sq = 0.0, length = 0.0, terminated = 0.0;
  const double weight = model.shaping_weight();
  for (long e = 0; e < episodes; ++e) {
    AgrState s;
    model.sample_initial(s, rng);
    double total = 0.0, discount = 1.0;
    int t = 0;
    bool done = false;
    for (; t < max_steps && !done; ++t) {
      const int action = fixed_action(policy, model, t, rng);
      const auto before = model.probe(s);
      const StepResult r = model.step(s, action, rng);
      double reward = r.reward;
      if (shaped) reward += weight * model.shaping_delta(before, s, action);
      total += discount * reward;
      discount *= model.discount(action);
      done = r.terminal;
    }
    sum += total;
    sum_sq += total * total;
    length += t;
    terminated += done ? 1.0 : 0.0;
  }
  PolicyStats out;
  out.episodes = episodes;
  const auto n = static_cast<double>(episodes);
  out.mean = sum / n;
  const double variance = episodes > 1 ? (sum_sq - sum * sum / n) / (n - 1) : 0.0;
  out.standard_error = std::sqrt(std::max(0.0, variance) / n);
  out.mean_length = length / n;
  out.terminated_fraction = terminated / n;
  return out;
}

}  // namespace agr
