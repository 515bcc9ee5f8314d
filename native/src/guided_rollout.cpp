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
  if (s.needed & b) {
    // A part only some types use, the type not known, and no part that could tell the
    // type on the hotel or the table: no reading will ever tell it, so a robot that does
    // not know the type can only guess, by its estimate: bring a part of the believed
    // type (the wrong one in the worlds of another type). Bringing the needed part itself
    // would read the type off the hidden world, and a look followed by that sure delivery
    // always seemed better than a guess now: bayes-rage looked until the horizon (2 of 20
    // small-hotel episodes at each α >= 0.65). Where a telling part is at hand the worker
    // may still reveal the type, and the rollout keeps bringing the needed part.
    const bool telling_at_hand = (specific_ & (s.assembled | s.available)) != 0;
    if (!(specific_ & b) || type_informed(s, b)) return kFirstBring + part;
    if (telling_at_hand) {
      // Rule blind_guided_rollouts: bringing the part the worker waits for reads the
      // type off the hidden world, so every root action was judged by rollouts that
      // know the type, and a look ("then the rollout brings the right part") beat every
      // delivery until the belief was sure: bayes-rage looked while the worker waited,
      // 47 s longer than the omniscient robot where every telling part is missing. A
      // blind rollout waits for the worker to show the type, as the robot must.
      if (!d_.rules.blind_guided_rollouts) return kFirstBring + part;
      return type_informative(s.assembled) ? kInspectType : kPerceive;
    }
    uint32_t guess = type_mask_[s.believed_type] & specific_ & ~s.assembled & ~s.available & s.stocked & all_;
    if (guess & b) return kFirstBring + part;
    if (guess == 0) return kPerceive;
    int nth = static_cast<int>(rng.below(static_cast<uint32_t>(__builtin_popcount(guess))));
    for (; nth > 0; --nth) guess &= guess - 1;
    return kFirstBring + __builtin_ctz(guess);
  }
  if (!(s.asm_reliable & b)) return kPerceive;
  if ((specific_ & b) && !type_informed(s, b)) return type_informative(s.assembled) ? kInspectType : kPerceive;
  return kFirstBring + part;
}

}  // namespace agr
