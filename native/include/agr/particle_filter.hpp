// A particle filter over any domain (see domain.hpp), apart from the search: the belief
// updater that a planner written elsewhere (in Python) can pair with its own search.
//
// One update draws `wanted` particles of the belief after (action, observation) by
// rejection: each try samples a particle of the current belief, steps a copy with the
// real action and keeps it when the step's observation is the real one, so the new
// particles are exact samples of the posterior over the current particles. (The
// search's local moves are not used: under the published profile they accept particles
// that do not explain the observation.) After `attempts` tries a draw gives up, so the
// result may hold fewer particles (none: the belief is lost).
#pragma once

#include <cstdint>
#include <vector>

#include "agr/domain.hpp"
#include "agr/rng.hpp"

namespace agr {

template <class D>
std::vector<typename D::State> filter_particles(const D& domain,
                                                const std::vector<typename D::State>& particles,
                                                int action, uint64_t observation, long wanted,
                                                int attempts, Rng& rng) {
  std::vector<typename D::State> next;
  if (particles.empty() || wanted <= 0) return next;
  next.reserve(static_cast<size_t>(wanted));
  const auto count = static_cast<uint32_t>(particles.size());
  for (long i = 0; i < wanted; ++i) {
    for (int attempt = 0; attempt < attempts; ++attempt) {
      typename D::State s = particles[rng.below(count)];
      const StepResult r = domain.step(s, action, rng);
      if (r.observation == observation) {
        next.push_back(s);
        break;
      }
    }
  }
  return next;
}

}  // namespace agr
