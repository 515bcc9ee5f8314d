// A rollout policy guided by the simulated world's truth (SearchParams::guided_rollouts).
//
// Why: RAGE's greedy potential-guided rollouts try every action once and keep the best
// one-step score, so a rollout makes the deliveries a single sample happens to favour,
// and the values of root actions whose subtrees are still shallow come from those
// weak rollouts: the search then prefers the first-explored action (README, "Decision
// quality"). A rollout state is one sampled world, so the rollout may act as a robot
// that knows it would: bring the true type's parts that are neither on the hotel nor
// in the inventory, needed ones first, after the looks that make the delivery count as
// informed (the rewards read the running estimates) unless the worker already waits
// for the part, and otherwise watch the worker.
// Every root action is then judged by the same, near-omniscient continuation, which
// costs one model step per rollout step instead of one per legal action.
#include "agr/agr_model.hpp"

namespace agr {

int AgrModel::guided_action(const State& s, Rng& rng) const {
  const uint32_t missing = type_mask_[s.type] & ~s.assembled & ~s.available & s.stocked & all_;
  if (s.complete || missing == 0) return kPerceive;
  // Needed parts first; otherwise a uniformly chosen missing part.
  uint32_t pool = (s.needed & missing) ? (s.needed & missing) : missing;
  int pick = static_cast<int>(rng.below(static_cast<uint32_t>(__builtin_popcount(pool))));
  for (; pick > 0; --pick) pool &= pool - 1;
  const int part = __builtin_ctz(pool);
  const uint32_t b = 1u << part;
  if (!(s.inv_reliable & b)) return kInspectInventory;
  // The worker is waiting for it: bring it even if the type is not yet known (when
  // every part that would tell the type is missing, waiting cannot tell it).
  if (s.needed & b) return kFirstBring + part;
  if (!(s.asm_reliable & b)) return kPerceive;
  if ((specific_ & b) && !type_informed(s, b)) return type_informative(s.assembled) ? kInspectType : kPerceive;
  return kFirstBring + part;
}

}  // namespace agr
