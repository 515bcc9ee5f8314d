// What the planners need from a domain (a POMDP generative model).
//
// A domain is a class with:
//   using State = ...;                       // trivially copyable: a particle is a memcpy
//   int num_actions() const;
//   double discount(int action) const;      // γ for a step with this action
//   void sample_initial(State&, Rng&) const;
//   StepResult step(State&, int action, Rng&) const;
//   // Reinvigoration: perturb a particle that has just been stepped with the real
//   // action; return false to reject it (spec §7 "local moves").
//   bool local_move(State&, int last_action, uint64_t last_obs, Rng&) const;
//   // False only when no step of `s` with the real action followed by a local move
//   // can be accepted for that observation: the transform skips the step (an exact
//   // shortcut, the accepted particles' distribution is unchanged).
//   bool may_explain(const State& s, int last_action, uint64_t last_obs) const;
//   // Actions a uniformly random rollout draws from in this state, and the same
//   // set as a bit mask for the search tree (at most 64 actions).
//   int rollout_actions(const State&, int* out) const;
//   uint64_t legal_actions(const State&) const;
//   static int action_group(int action);    // IRE's group of an action, -1 for none
//   static constexpr bool kHasShaping;      // RAGE's potential-based shaping (spec §8)
// and, when kHasShaping, the shaping interface of AgrModel (probe / shaping_delta /
// shaping_weight), RAGE's rollout policy (rollout_policy: only the domain knows
// which parts of its one-step trials the candidates may share) and IRE's groups
// (num_groups / all_groups), and a rollout's tail where nothing can finish the task
// (dead_end / dead_end_return) or where RAGE's policy can only look on (stalled /
// stalled_return). The planners are templates over the domain, so the hot
// loop has no virtual calls; nothing domain-specific is left in the search.
#pragma once

#include <cstdint>

namespace agr {

struct StepResult {
  uint64_t observation = 0;
  double reward = 0.0;
  bool terminal = false;
};

}  // namespace agr
