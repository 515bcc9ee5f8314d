// Python bindings of the native core: agr._native.
//
// Long native calls (planning, whole episodes, policy evaluation) release the GIL.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/belief_planner.hpp"
#include "agr/exact_belief.hpp"
#include "agr/limits.hpp"
#include "agr/episodes.hpp"
#include "agr/particle_filter.hpp"
#include "agr/pomcp.hpp"
#include "agr/rocksample.hpp"

namespace py = pybind11;
using namespace agr;

namespace {

const char* activity_name(Activity a) {
  switch (a) {
    case Activity::None: return "none";
    case Activity::Wait: return "wait";
    case Activity::Assemble: return "assemble";
    case Activity::Remove: return "remove";
  }
  return "none";
}

const char* result_name(WorkerResult r) {
  switch (r) {
    case WorkerResult::Ok: return "ok";
    case WorkerResult::Fail: return "fail";
    case WorkerResult::Done: return "done";
  }
  return "ok";
}

py::dict diagnostics_dict(const Diagnostics& d) {
  py::list actions;
  for (const auto& a : d.actions) {
    py::dict row;
    row["action"] = a.action;
    row["visits"] = a.visits;
    row["value"] = a.value;
    actions.append(row);
  }
  py::dict out;
  out["action"] = d.action;
  out["random_fallback"] = d.random_fallback;
  out["stopped"] = d.stopped;
  out["reused_visits"] = d.reused_visits;
  out["threads"] = d.threads;
  out["actions"] = actions;
  out["simulations"] = d.simulations;
  out["seconds"] = d.seconds;
  out["tree_nodes"] = d.tree_nodes;
  out["particle_capacity"] = d.particle_capacity;
  out["max_tree_depth"] = d.max_tree_depth;
  out["particles"] = d.particles;
  out["relevance"] = d.relevance;
  out["active_parts"] = d.active_parts;
  return out;
}

py::dict episode_dict(const EpisodeResult& e) {
  py::dict out;
  out["discounted_return"] = e.discounted_return;
  out["undiscounted_return"] = e.undiscounted_return;
  out["steps"] = e.steps;
  out["terminated"] = e.terminated;
  out["ran_out_of_particles"] = e.ran_out_of_particles;
  out["seconds"] = e.seconds;
  out["simulations"] = e.simulations;
  return out;
}

// The belief over the true world, from the particles: fractions, which sum to 1 over types.
// A rollout tail of the model (dead_end_return, stalled_return), its step count checked.
template <double (AgrModel::*Tail)(AgrState&, int, bool, Rng&) const>
double checked_tail(const AgrModel& self, AgrState& s, int steps, bool shaped, Rng& rng) {
  if (steps < 0) throw py::value_error("steps: must be >= 0");
  return (self.*Tail)(s, steps, shaped, rng);
}

py::dict agr_belief(const AgrModel& model, const std::vector<AgrState>& particles) {
  const int n = model.num_parts(), k = model.num_types();
  std::vector<double> type(static_cast<size_t>(k)), assembled(static_cast<size_t>(n)),
      empty(static_cast<size_t>(n)), needed(static_cast<size_t>(n));
  for (const auto& s : particles) {
    type[s.type] += 1;
    for (int p = 0; p < n; ++p) {
      assembled[static_cast<size_t>(p)] += (s.assembled >> p) & 1u;
      empty[static_cast<size_t>(p)] += !((s.available >> p) & 1u);
      needed[static_cast<size_t>(p)] += (s.needed >> p) & 1u;
    }
  }
  const double count = particles.empty() ? 1.0 : static_cast<double>(particles.size());
  for (auto* v : {&type, &assembled, &empty, &needed})
    for (auto& x : *v) x /= count;
  py::dict out;
  out["particles"] = particles.size();
  out["p_type"] = type;
  out["p_assembled"] = assembled;
  out["p_empty"] = empty;
  out["p_needed"] = needed;
  if (!particles.empty()) {
    const auto est = model.estimates(particles.front());
    py::dict e;
    e["p_type"] = est.p_type;
    e["p_assembled"] = est.p_assembled;
    e["p_empty"] = est.p_empty;
    e["type_assumed"] = est.type_assumed;
    out["estimates"] = e;
  }
  return out;
}

Activity parse_activity(const std::string& name) {
  if (name == "none") return Activity::None;
  if (name == "wait") return Activity::Wait;
  if (name == "assemble") return Activity::Assemble;
  if (name == "remove") return Activity::Remove;
  throw py::value_error("activity: unknown '" + name + "' (none, wait, assemble, remove)");
}

WorkerResult parse_result(const std::string& name) {
  if (name == "ok") return WorkerResult::Ok;
  if (name == "fail") return WorkerResult::Fail;
  if (name == "done") return WorkerResult::Done;
  throw py::value_error("result: unknown '" + name + "' (ok, fail, done)");
}

// A hidden world as (type, assembled, available, needed, activity, object, result,
// complete, known, flip) (the lazy exact belief): `available` holds the known bits,
// those outside `known` are fair coins, and exactly one bit of a non-empty `flip` set,
// uniformly chosen, differs from `available`.
py::tuple world_tuple(const HiddenWorld& h) {
  return py::make_tuple(h.type, h.assembled, h.available & h.known, h.needed, activity_name(h.activity),
                        h.object == kNoPart ? -1 : static_cast<int>(h.object), result_name(h.result),
                        h.complete, h.known, h.flip);
}

// The 8-tuple without `known` (every bit known) is accepted as before.
HiddenWorld world_from(const py::tuple& t, uint32_t all) {
  if (t.size() < 8 || t.size() > 10)
    throw py::value_error(
        "world: (type, assembled, available, needed, activity, object, result, complete[, known[, flip]])");
  HiddenWorld h;
  h.type = t[0].cast<uint8_t>();
  h.assembled = t[1].cast<uint32_t>();
  h.available = t[2].cast<uint32_t>();
  h.needed = t[3].cast<uint32_t>();
  h.activity = parse_activity(t[4].cast<std::string>());
  const int object = t[5].cast<int>();
  h.object = object < 0 ? kNoPart : static_cast<uint8_t>(object);
  h.result = parse_result(t[6].cast<std::string>());
  h.complete = t[7].cast<bool>();
  h.known = t.size() >= 9 ? t[8].cast<uint32_t>() & all : all;
  h.available &= h.known;
  h.flip = t.size() == 10 ? t[9].cast<uint32_t>() & h.known : 0;
  if (h.flip && (__builtin_popcount(h.flip) < 2 || h.known != all))
    throw py::value_error("world: a flip set has at least two bits, all of them and every other bit known");
  return h;
}

/// The exact belief's bookkeeping (states held, mass pruned, memory), as Python sees it.
py::dict exact_stats(const ExactBelief& b) {
  const auto& st = b.stats();
  py::dict d;
  d["states"] = st.states;
  d["peak_states"] = st.peak_states;
  d["pruned_mass"] = st.pruned_mass;
  d["unexplained"] = st.unexplained;
  d["updates"] = st.updates;
  d["bytes"] = b.bytes();
  d["peak_bytes"] = st.peak_bytes;
  d["lazy_inventory"] = b.lazy_inventory();
  return d;
}

py::dict exact_summary(const AgrModel& model, const ExactBelief& b) {
  py::dict out;
  out["particles"] = b.size();
  out["p_type"] = b.p_type();
  out["p_assembled"] = b.p_assembled();
  out["p_empty"] = b.p_empty();
  out["p_needed"] = b.p_needed();
  const auto est = model.estimates(b.estimates());
  py::dict e;
  e["p_type"] = est.p_type;
  e["p_assembled"] = est.p_assembled;
  e["p_empty"] = est.p_empty;
  e["type_assumed"] = est.type_assumed;
  out["estimates"] = e;
  out["exact"] = exact_stats(b);
  return out;
}

template <class D>
void bind_planner(py::module_& m, const char* name, const char* doc) {
  using P = Pomcp<D>;
  auto cls = py::class_<P>(m, name, doc);
  cls
      .def(py::init<const D&, SearchParams, uint64_t>(), py::arg("model"), py::arg("params"),
           py::arg("seed"), py::keep_alive<1, 2>())
      .def(
          "reset",
          [](P& self, long particles) {
            check_limit("planner.particles", static_cast<double>(particles), "particles");
            self.reset(particles);
          },
          py::arg("particles"), "Draw a fresh initial belief of this many particles.")
      .def(
          "plan",
          [](P& self, long simulations, double time_limit) {
            check_budget(simulations, time_limit);
            Diagnostics d;
            {
              py::gil_scoped_release release;
              self.plan(simulations, time_limit, &d);
            }
            return diagnostics_dict(d);
          },
          py::arg("simulations") = 0, py::arg("time_limit") = 0.0,
          "Search and return the decision's diagnostics (the chosen action under 'action').")
      .def(
          "update",
          [](P& self, int action, uint64_t observation) {
            py::gil_scoped_release release;
            return self.update(action, observation);
          },
          py::arg("action"), py::arg("observation"),
          "Move the belief to h·a·o; False when no particle is left.")
      .def(
          "set_particles",
          [](P& self, const typename D::State& s, long count) { self.set_particles(s, count); },
          py::arg("state"), py::arg("count"),
          "Make the belief `count` copies of one state (a fully observed world).")
      .def("stop", &P::stop,
           "Ask a plan() running on another thread to end after its current simulation.")
      .def_property_readonly("out_of_particles", &P::out_of_particles)
      .def_property_readonly("root_visits", &P::root_visits,
                             "Visits at the search trees' roots (after an update: those kept).")
      .def_property_readonly("threads", [](const P& self) { return self.params().threads; })
      .def("set_threads", &P::set_threads, py::arg("threads"),
           "Search on this many threads from now on (0: every core); a change clears the trees.")
      .def_property_readonly("particle_count", [](const P& self) { return self.particles().size(); })
      .def(
          "particles", [](const P& self) { return self.particles(); },
          "Copies of the belief's particles (for tests and diagnostics: a list of states).");
  if constexpr (D::kHasShaping) {
    cls.def("set_active_parts", &P::set_active_groups, py::arg("parts"),
            "IRE told the truth: only deliveries of these parts (bit p = part p) from now on, "
            "at the root and in the rollouts; needs params.ire.");
  }
}

template <class D>
std::vector<py::dict> run_episodes(const D& domain, const SearchParams& params, long simulations,
                                   double time_limit, const std::vector<uint64_t>& seeds,
                                   int max_steps) {
  check_budget(simulations, time_limit);
  std::vector<EpisodeResult> results(seeds.size());
  {
    py::gil_scoped_release release;
    for (size_t i = 0; i < seeds.size(); ++i)
      results[i] = run_planner_episode(domain, params, simulations, time_limit, seeds[i], max_steps);
  }
  std::vector<py::dict> out;
  for (const auto& r : results) out.push_back(episode_dict(r));
  return out;
}

}  // namespace

PYBIND11_MODULE(_native, m) {
  m.doc() = "agr-assist native core: the AGR-POMDP, POMCP / RAGE and RockSample.";
  m.attr("MAX_PARTS") = kMaxParts;
  m.attr("MAX_TYPES") = kMaxTypes;
  m.attr("PERCEIVE") = static_cast<int>(kPerceive);
  m.attr("INSPECT_TYPE") = static_cast<int>(kInspectType);
  m.attr("INSPECT_INVENTORY") = static_cast<int>(kInspectInventory);
  m.attr("FIRST_BRING") = static_cast<int>(kFirstBring);
  m.def(
      "limits",
      [] {
        py::dict out;
        for (const Limit& l : kLimits)
          out[py::str(l.name)] = py::make_tuple(l.lo, l.hi, l.lo_open, l.hi_open, l.integer);
        return out;
      },
      "The range of every number the core takes (agr/limits.hpp): name -> (lo, hi, lo_open, "
      "hi_open, integer). The core raises ValueError outside them.");
  m.attr("BRING_FAILED") = static_cast<int>(kBringFailed);
  m.attr("BRING_DELIVERED") = static_cast<int>(kBringDelivered);
  m.attr("BRING_LOST") = static_cast<int>(kBringLost);

  py::class_<Rng>(m, "Rng", "A seeded xoshiro256** random number generator.")
      .def(py::init<uint64_t>(), py::arg("seed"))
      .def("uniform", &Rng::uniform)
      .def("below", &Rng::below, py::arg("n"))
      .def("fork", &Rng::fork);

  py::class_<Rewards>(m, "Rewards")
      .def(py::init<>())
      .def_readwrite("perceive", &Rewards::perceive)
      .def_readwrite("inspect_type", &Rewards::inspect_type)
      .def_readwrite("inspect_type_ambiguous", &Rewards::inspect_type_ambiguous)
      .def_readwrite("inspect_inventory", &Rewards::inspect_inventory)
      .def_readwrite("bring_failed", &Rewards::bring_failed)
      .def_readwrite("bring_uninformed", &Rewards::bring_uninformed)
      .def_readwrite("bring_needed", &Rewards::bring_needed)
      .def_readwrite("bring_anticipated", &Rewards::bring_anticipated)
      .def_readwrite("bring_unused", &Rewards::bring_unused)
      .def_readwrite("assemble_ok", &Rewards::assemble_ok)
      .def_readwrite("assemble_failed", &Rewards::assemble_failed)
      .def_readwrite("complete", &Rewards::complete);

  py::class_<Shaping>(m, "Shaping")
      .def(py::init<>())
      .def_readwrite("weight", &Shaping::weight)
      .def_readwrite("goal", &Shaping::goal)
      .def_readwrite("not_goal", &Shaping::not_goal)
      .def_readwrite("uncertain", &Shaping::uncertain)
      .def_readwrite("done_bonus", &Shaping::done_bonus)
      .def_readwrite("needed_bonus", &Shaping::needed_bonus);

  py::class_<Timing>(m, "Timing", "Action durations and the worker's pace (assist profile).")
      .def(py::init<>())
      .def_readwrite("pace", &Timing::pace)
      .def_readwrite("perceive", &Timing::perceive)
      .def_readwrite("inspect_type", &Timing::inspect_type)
      .def_readwrite("inspect_inventory", &Timing::inspect_inventory)
      .def_readwrite("bring", &Timing::bring);

  py::enum_<Profile>(m, "Profile", "Behaviour profiles of the model.")
      .value("ecmr2025", Profile::Ecmr2025)
      .value("assist", Profile::Assist);

  auto rules = py::class_<Rules>(m, "Rules", "The model's named rule switches (a profile is a preset).");
  rules.def(py::init<>())
      .def_static("preset", &rules_for, py::arg("profile"), "The preset rules of a profile.")
      .def("copy", [](const Rules& r) { return Rules(r); })
      .def("as_dict", [](const Rules& r) {
        py::dict out;
        for (const auto& info : kRuleTable) out[info.name] = r.*(info.field);
        return out;
      });
  for (const auto& info : kRuleTable) {
    const auto field = info.field;
    rules.def_property(
        info.name, [field](const Rules& r) { return r.*field; },
        [field](Rules& r, bool value) { r.*field = value; }, info.description);
  }
  {
    py::dict described;
    for (const auto& info : kRuleTable) described[info.name] = info.description;
    m.attr("RULES") = described;
  }

  py::class_<HotelDescription>(m, "HotelDescription", "Everything that defines one hotel instance.")
      .def(py::init<>())
      .def_property(
          "profile", [](const HotelDescription& d) { return d.profile; },
          &HotelDescription::set_profile, "Setting a profile also presets its rules.")
      .def_readwrite("rules", &HotelDescription::rules)
      .def_readwrite("part_names", &HotelDescription::part_names)
      .def_readwrite("type_names", &HotelDescription::type_names)
      .def_readwrite("types", &HotelDescription::types)
      .def_readwrite("accuracy", &HotelDescription::accuracy)
      .def_readwrite("expertise", &HotelDescription::expertise)
      .def_readwrite("pause", &HotelDescription::pause)
      .def_readwrite("bring_success", &HotelDescription::bring_success)
      .def_readwrite("bring_lost", &HotelDescription::bring_lost)
      .def_readwrite("discount", &HotelDescription::discount)
      .def_readwrite("horizon", &HotelDescription::horizon)
      .def_readwrite("entropy_threshold", &HotelDescription::entropy_threshold)
      .def_readwrite("assembled_floor", &HotelDescription::assembled_floor)
      .def_readwrite("rewards", &HotelDescription::rewards)
      .def_readwrite("shaping", &HotelDescription::shaping)
      .def_readwrite("timing", &HotelDescription::timing)
      .def_readwrite("storage_parts", &HotelDescription::storage_parts);

  py::class_<AgrState>(m, "AgrState", "One particle: the true world and the running estimates.")
      .def(py::init<>())
      .def("copy", [](const AgrState& s) { return AgrState(s); })
      // The true world may be set (tests, scripted scenarios); the estimates follow
      // from observations only (AgrModel.observe).
      .def_readwrite("assembled", &AgrState::assembled)
      .def_readwrite("available", &AgrState::available)
      .def_readwrite("needed", &AgrState::needed)
      .def_readwrite("stocked", &AgrState::stocked)
      .def_readwrite("type", &AgrState::type)
      .def_readonly("complete", &AgrState::complete)
      .def_readonly("type_assumed", &AgrState::type_assumed)
      .def_property_readonly("activity", [](const AgrState& s) { return activity_name(s.activity); })
      .def_property_readonly("result", [](const AgrState& s) { return result_name(s.result); })
      .def_property_readonly("object", [](const AgrState& s) { return s.object == kNoPart ? -1 : s.object; });

  py::class_<AgrModel>(m, "AgrModel", "The AGR-POMDP generative model (profile ecmr2025).")
      .def(py::init<HotelDescription>(), py::arg("description"))
      .def_property_readonly("num_parts", &AgrModel::num_parts)
      .def_property_readonly("timed", &AgrModel::timed, "One step is one robot action of its duration.")
      .def_property_readonly("num_types", &AgrModel::num_types)
      .def_property_readonly("num_actions", &AgrModel::num_actions)
      .def("discount", &AgrModel::discount, py::arg("action"), "γ of a step with this action.")
      .def_property_readonly("specific_mask", &AgrModel::specific_mask)
      .def("type_mask", &AgrModel::type_mask, py::arg("type"))
      .def("sample_initial",
           [](const AgrModel& self, Rng& rng) {
             AgrState s;
             self.sample_initial(s, rng);
             return s;
           },
           py::arg("rng"))
      .def("step",
           [](const AgrModel& self, AgrState& s, int action, Rng& rng) {
             if (action < 0 || action >= self.num_actions())
               throw py::value_error("action: " + std::to_string(action) + " is out of range [0, " +
                                     std::to_string(self.num_actions()) + ")");
             const StepResult r = self.step(s, action, rng);
             return py::make_tuple(r.observation, r.reward, r.terminal);
           },
           py::arg("state"), py::arg("action"), py::arg("rng"),
           "Step the state in place; returns (observation, reward, terminal).")
      .def("observe",
           [](const AgrModel& self, AgrState& s, int action, uint64_t observation) {
             switch (action) {
               case kPerceive: self.update_assembled(s, observation); break;
               case kInspectInventory: self.update_inventory(s, observation); break;
               case kInspectType: self.update_type(s, observation); break;
               default: throw py::value_error("action: only perception actions update estimates");
             }
           },
           py::arg("state"), py::arg("action"), py::arg("observation"),
           "Apply a perception observation to the state's running estimates (spec §4).")
      .def("local_move", &AgrModel::local_move, py::arg("state"), py::arg("last_action"),
           py::arg("last_observation"), py::arg("rng"))
      .def("may_explain", &AgrModel::may_explain, py::arg("state"), py::arg("last_action"),
           py::arg("last_observation"),
           "False when no step with the action and local move can explain the observation.")
      .def("legal_actions", &AgrModel::legal_actions, py::arg("state"),
           "Bit mask of the actions legal in this state (bit a: action a); a delivery "
           "needs a box left in storage.")
      .def("encode", &AgrModel::encode, py::arg("mask"))
      .def("decode", &AgrModel::decode, py::arg("observation"))
      .def("bring_reward", &AgrModel::bring_reward, py::arg("state"), py::arg("part"))
      .def(
          "set_type_posterior",
          [](const AgrModel& self, AgrState& s, const std::vector<double>& p_type) {
            if (p_type.size() != static_cast<size_t>(self.num_types()))
              throw py::value_error("p_type: expected " + std::to_string(self.num_types()) + " probabilities");
            self.set_type_posterior(s, p_type);
          },
          py::arg("state"), py::arg("p_type"),
          "Make the state's running type estimate this posterior (then the INSPECT_TYPE answers to come).")
      .def(
          "potential", [](const AgrModel& self, const AgrState& s) { return self.potential(s); },
          py::arg("state"), "RAGE's potential Φ(s) (spec §8).")
      .def(
          "rollout_trials",
          [](const AgrModel& self, const AgrState& s, Rng& rng) {
            std::vector<RolloutTrial> trials(static_cast<size_t>(kMaxParts + kFirstBring));
            const int count = self.rollout_trials(s, self.part_mask(), rng, trials.data());
            py::list out;
            for (int i = 0; i < count; ++i)
              out.append(py::make_tuple(trials[static_cast<size_t>(i)].action,
                                        trials[static_cast<size_t>(i)].score));
            return out;
          },
          py::arg("state"), py::arg("rng"),
          "RAGE's rollout trials from this state: [(action, score)], every part active.")
      .def(
          "rollout_action",
          [](const AgrModel& self, const AgrState& s, Rng& rng) {
            return self.rollout_policy(s, self.part_mask(), rng);
          },
          py::arg("state"), py::arg("rng"),
          "The action RAGE's rollout policy takes from this state (every part active): "
          "the best rollout trial, ties at random.")
      .def(
          "delivery_bound",
          [](const AgrModel& self, const AgrState& s) { return self.delivery_bound(s, self.part_mask()); },
          py::arg("state"),
          "An upper bound on every delivery trial's score from this state, known before "
          "the trip is sampled (inf: none, -inf: no delivery).")
      .def(
          "worker_choice",
          [](const AgrModel& self, const AgrState& s, Rng& rng) {
            static const char* names[] = {"complete", "remove", "pause", "idle", "fetch"};
            const WorkerChoice c = self.worker_choice(s, rng);
            return py::make_tuple(names[static_cast<int>(c.move)], c.part);
          },
          py::arg("state"), py::arg("rng"),
          "The idle worker's next move (spec §5): (move, part), part -1 when none.")
      .def("shaping_delta",
           [](const AgrModel& self, const AgrState& before, const AgrState& after, int action) {
             return self.shaping_delta(self.probe(before), after, action);
           },
           py::arg("before"), py::arg("after"), py::arg("action"),
           "RAGE's Δ(s, s', a) of spec §8 (before the weight α_PGS).")
      .def(
          "with_rules",
          [](const AgrModel& self, const Rules& rules) {
            HotelDescription d = self.description();
            d.rules = rules;
            return AgrModel(std::move(d));
          },
          py::arg("rules"),
          "The same model with other rule switches (a planner's own objective, e.g. bayes-rage's).")
      .def("guided_action", &AgrModel::guided_action, py::arg("state"), py::arg("rng"),
           "The guided rollout policy's action in this sampled world (SearchParams.guided_rollouts).")
      .def(
          "omniscient_action", [](const AgrModel& m, const AgrState& world) { return omniscient_action(m, world); },
          py::arg("world"),
          "The omniscient robot's action in the true world: the true type's parts neither mounted nor at "
          "hand (and still in storage), the one the worker waits for (`needed`) first, in part order; "
          "else PERCEIVE. The reference of the native episodes and of the `omniscient` plugin.")
      .def("dead_end", &AgrModel::dead_end, py::arg("state"),
           "Rule dead_end_rollouts: a part of the true type is nowhere, so the hotel can never be finished.")
      .def("dead_end_return", &checked_tail<&AgrModel::dead_end_return>, py::arg("state"), py::arg("steps"),
           py::arg("shaped"), py::arg("rng"),
           "A rollout's tail at a dead end: the discounted return of `steps` looks (state advanced).")
      .def("stalled", &AgrModel::stalled, py::arg("state"),
           "Rule stalled_rollouts: RAGE's rollout policy can only look on from this state.")
      .def("stalled_return", &checked_tail<&AgrModel::stalled_return>, py::arg("state"), py::arg("steps"),
           py::arg("shaped"), py::arg("rng"),
           "A stalled rollout's tail: the look-on return plus the potential its inventory looks still "
           "earn (state advanced).")
      .def(
          "rollout_score",
          [](const AgrModel& self, const AgrState& before, const AgrState& after, int action,
             double reward) { return self.pgs_score(self.probe(before), after, action, reward); },
          py::arg("before"), py::arg("after"), py::arg("action"), py::arg("reward"),
          "What RAGE's rollout policy maximises over its one-step trials.")
      .def_property_readonly(
          "rules", [](const AgrModel& self) { return self.description().rules; },
          "The rule switches this model was built with (a copy).")
      .def("entropy_reliable", &AgrModel::entropy_reliable, py::arg("p"))
      .def("consistent_types", &AgrModel::consistent_types, py::arg("assembled"),
           "Bit mask of the types whose parts include every assembled part.")
      .def("type_informative", &AgrModel::type_informative, py::arg("assembled"),
           "Whether INSPECT_TYPE answers informatively with these parts assembled.")
      .def("observation_likelihood", &AgrModel::observation_likelihood, py::arg("state"),
           py::arg("action"), py::arg("observation"), "P(observation | state) of a perception action.")
      .def("estimates",
           [](const AgrModel& self, const AgrState& s) {
             const auto e = self.estimates(s);
             py::dict out;
             out["p_type"] = e.p_type;
             out["p_assembled"] = e.p_assembled;
             out["p_empty"] = e.p_empty;
             out["type_assumed"] = e.type_assumed;
             return out;
           },
           py::arg("state"));

  py::class_<SearchParams>(m, "SearchParams", "Configuration of POMCP / RAGE.")
      .def(py::init<>())
      .def_readwrite("exploration", &SearchParams::exploration)
      .def_readwrite("max_depth", &SearchParams::max_depth)
      .def_readwrite("expand_count", &SearchParams::expand_count)
      .def_readwrite("shaping", &SearchParams::shaping)
      .def_readwrite("pgs_rollouts", &SearchParams::pgs_rollouts)
      .def_readwrite("ire", &SearchParams::ire)
      .def_readwrite("transforms", &SearchParams::transforms)
      .def_readwrite("transform_attempts", &SearchParams::transform_attempts)
      .def_readwrite("min_particles", &SearchParams::min_particles,
                     "reinvigoration refills the next belief up to this many particles (0: S/16 transforms only)")
      .def_readwrite("threads", &SearchParams::threads,
                     "search trees run in parallel (root parallelisation); 0: all cores")
      .def_readwrite("reuse", &SearchParams::reuse,
                     "keep the subtree of the action taken and the observation received")
      .def_readwrite("root_halving", &SearchParams::root_halving,
                     "sequential halving over the root actions (simulation budgets)")
      .def_readwrite("guided_rollouts", &SearchParams::guided_rollouts,
                     "rollouts follow the domain's guided_action (overrides pgs_rollouts)")
      .def_readwrite("max_backup", &SearchParams::max_backup,
                     "> 0: a node below the root backs up its best action's value "
                     "(actions with at least this many visits)");
  m.def("resolve_threads", &resolve_threads, py::arg("requested"),
        "The thread count a planner uses for `threads` (0: every core of this machine).");

  bind_planner<AgrModel>(m, "AgrPlanner", "POMCP / RAGE over the AGR-POMDP.");
  m.def(
      "summarise_particles",
      [](const AgrModel& model, const std::vector<AgrState>& particles) {
        return agr_belief(model, particles);
      },
      py::arg("model"), py::arg("particles"),
      "Belief summary of any particle set (the same fractions agr_belief reports).");
  m.def(
      "filter_particles",
      [](const AgrModel& model, const std::vector<AgrState>& particles, int action,
         uint64_t observation, long wanted, int attempts, Rng& rng) {
        if (action < 0 || action >= model.num_actions())
          throw py::value_error("action: " + std::to_string(action) + " is out of range");
        std::vector<AgrState> next;
        {
          py::gil_scoped_release release;
          next = filter_particles(model, particles, action, observation, wanted, attempts, rng);
        }
        return next;
      },
      py::arg("model"), py::arg("particles"), py::arg("action"), py::arg("observation"),
      py::arg("wanted"), py::arg("attempts"), py::arg("rng"),
      "One step of the particle filter: `wanted` particles of h·a·o by rejection.");
  m.def(
      "agr_belief",
      [](const Pomcp<AgrModel>& planner) { return agr_belief(planner.domain(), planner.particles()); },
      py::arg("planner"), "Belief summary of a planner's particles.");

  py::class_<ExactBelief>(m, "ExactBelief", "The exact posterior over the hidden world.")
      .def(py::init<const AgrModel&, size_t, double, bool>(), py::arg("model"),
           py::arg("max_states") = ExactBelief::kMaxJointStates, py::arg("floor") = 1e-13,
           py::arg("lazy_inventory") = true, py::keep_alive<1, 2>(),
           "lazy_inventory=False: every inventory set enumerated from the start (for comparisons).")
      .def_static("supported", &ExactBelief::supported, py::arg("model"))
      .def("reset", &ExactBelief::reset)
      .def(
          "update",
          [](ExactBelief& self, int action, uint64_t observation) {
            py::gil_scoped_release release;
            return self.update(action, observation);
          },
          py::arg("action"), py::arg("observation"),
          "Bayes' rule after a non-terminal real step; False if nothing explained it.")
      .def(
          "elapse",
          [](ExactBelief& self, int action) {
            py::gil_scoped_release release;
            return self.elapse(action);
          },
          py::arg("action"),
          "A look taken that observed nothing: its time passes (the world's transition, no "
          "likelihood), the running estimates stay. ValueError for a delivery.")
      .def_property_readonly("p_type", &ExactBelief::p_type)
      .def_property_readonly("p_assembled", &ExactBelief::p_assembled)
      .def_property_readonly("p_empty", &ExactBelief::p_empty)
      .def_property_readonly("p_needed", &ExactBelief::p_needed)
      .def_property_readonly("p_complete", &ExactBelief::p_complete)
      .def("__len__", &ExactBelief::size)
      .def("support",
           [](const ExactBelief& self) {
             py::list out;
             for (size_t i = 0; i < self.size(); ++i)
               out.append(py::make_tuple(world_tuple(self.world(i)), self.probability(i)));
             return out;
           },
           "[(world, probability)], world = (type, assembled, available, needed, activity, "
           "object, result, complete, known, flip); available bits outside known are fair coins, "
           "and exactly one bit of a non-empty flip set differs from available.")
      .def("transition",
           [](const ExactBelief& self, const py::tuple& world, int action, uint64_t observation, bool weigh) {
             std::vector<std::pair<HiddenWorld, double>> out;
             self.transition(world_from(world, self.model().part_mask()), action, observation, weigh, out);
             py::list rows;
             for (const auto& [h, p] : out) rows.append(py::make_tuple(world_tuple(h), p));
             return rows;
           },
           py::arg("world"), py::arg("action"), py::arg("observation") = 0, py::arg("weigh") = false,
           "The enumerated step of one hidden world: [(world, probability)].")
      .def(
          "sample",
          [](const ExactBelief& self, size_t count, Rng& rng) {
            std::vector<AgrState> out;
            self.sample(count, rng, out);
            return out;
          },
          py::arg("count"), py::arg("rng"),
          "Root states drawn from the posterior (unknown inventory bits as fair coins).")
      .def_property_readonly("lazy_inventory", &ExactBelief::lazy_inventory)
      .def_property_readonly("stats", &exact_stats);

  py::class_<BeliefPlanner>(m, "BeliefPlanner", "RAGE's search from the exact belief.")
      .def(py::init<const AgrModel&, SearchParams, uint64_t, bool, bool, size_t>(), py::arg("model"),
           py::arg("params"), py::arg("seed"), py::arg("exact") = true, py::arg("posterior_type") = false,
           py::arg("max_states") = size_t{1} << 17, py::keep_alive<1, 2>())
      .def("reset", &BeliefPlanner::reset, py::arg("particles"))
      .def(
          "plan",
          [](BeliefPlanner& self, long simulations, double time_limit) {
            Diagnostics d;
            {
              py::gil_scoped_release release;
              self.plan(simulations, time_limit, &d);
            }
            return diagnostics_dict(d);
          },
          py::arg("simulations") = 0, py::arg("time_limit") = 0.0)
      .def(
          "update",
          [](BeliefPlanner& self, int action, uint64_t observation) {
            py::gil_scoped_release release;
            return self.update(action, observation);
          },
          py::arg("action"), py::arg("observation"))
      .def(
          "elapse",
          [](BeliefPlanner& self, int action) {
            py::gil_scoped_release release;
            return self.elapse(action);
          },
          py::arg("action"),
          "A look taken that observed nothing: the exact belief ages by its time (True); "
          "False with particles, whose belief stays as it was.")
      .def("stop", &BeliefPlanner::stop, "End a plan in progress after its current simulation.")
      .def("set_threads", &BeliefPlanner::set_threads, py::arg("threads"),
           "Search on this many threads from now on (0: every core); a new count clears the trees.")
      .def_property("doubt", &BeliefPlanner::doubt, &BeliefPlanner::set_doubt,
                    "The root's delivery rules (exact belief, timed model; 0: off): no delivery more "
                    "likely than this to be redundant; bring a delivery useful with at least 1 - doubt "
                    "instead of looking.")
      .def_property_readonly("exact", &BeliefPlanner::exact)
      .def_property_readonly("fell_back", &BeliefPlanner::fell_back,
                             "The exact belief outgrew its real-time cap and the planner took particles.")
      .def(
          "root_rules",
          [](const BeliefPlanner& self) {
            const auto rules = self.root_rules();
            py::dict settle;
            for (int part = 0; part < self.search().domain().num_parts(); ++part)
              if ((rules.held >> (kFirstBring + part)) & 1u) settle[py::int_(part)] = rules.settle[static_cast<size_t>(part)];
            py::dict out;
            out["allowed"] = rules.allowed;
            out["held"] = rules.held;
            out["settle"] = settle;
            return out;
          },
          "The root's delivery rules now (see doubt): the root actions left open (bit a), the deliveries "
          "held back by the doubt alone, and per held part the look that settles it.")
      .def("support",
           [](const BeliefPlanner& self) {
             py::list out;
             if (const ExactBelief* b = self.belief())
               for (size_t i = 0; i < b->size(); ++i)
                 out.append(py::make_tuple(world_tuple(b->world(i)), b->probability(i)));
             return out;
           },
           "The exact belief's support [(world, probability)] (empty without the exact belief).")
      .def_property_readonly("out_of_particles",
                             [](const BeliefPlanner& self) { return !self.exact() && self.search().out_of_particles(); })
      .def("belief", [](const BeliefPlanner& self) {
        if (self.exact()) return exact_summary(self.search().domain(), *self.belief());
        return agr_belief(self.search().domain(), self.search().particles());
      });

  m.def(
      "run_quality_episodes",
      [](const AgrModel& model, const SearchParams& params, bool exact, long simulations,
         const std::vector<uint64_t>& seeds, int max_steps, int type, long long available, bool omniscient,
         bool posterior_type, const AgrModel* environment, double doubt) {
        std::vector<QualityEpisode> results(seeds.size());
        {
          py::gil_scoped_release release;
          for (size_t i = 0; i < seeds.size(); ++i)
            results[i] = run_quality_episode(model, params, exact, simulations, seeds[i], max_steps, type, available,
                                             omniscient, posterior_type, environment, doubt);
        }
        py::list out;
        for (const auto& r : results) {
          py::dict d = episode_dict(r.episode);
          d["deliveries"] = r.deliveries;
          d["redundant"] = r.redundant;
          d["wrong_type"] = r.wrong_type;
          d["wrong_when_sure"] = r.wrong_when_sure;
          d["min_true_type"] = r.min_true_type;
          d["waiting_seconds"] = r.waiting_seconds;
          d["needed_seconds"] = r.needed_seconds;
          d["failed_decisions"] = r.failed_decisions;
          d["seconds_to_complete"] = r.seconds_to_complete;
          out.append(d);
        }
        return out;
      },
      py::arg("model"), py::arg("params"), py::arg("exact"), py::arg("simulations"), py::arg("seeds"),
      py::arg("max_steps"), py::arg("type") = -1, py::arg("available") = -1, py::arg("omniscient") = false,
      py::arg("posterior_type") = false, py::arg("environment") = nullptr, py::arg("doubt") = 0.0,
      "Episodes of the belief planner (exact=False: RAGE's particles; omniscient=True: the omniscient robot, "
      "no search) with delivery counts, model seconds of worker waiting and to completion; the world follows "
      "`environment` when given (same parts and types), else `model`.");

  py::class_<RockState>(m, "RockState", "A RockSample state.")
      .def(py::init<>())
      .def("copy", [](const RockState& s) { return RockState(s); })
      .def_readonly("x", &RockState::x)
      .def_readonly("y", &RockState::y)
      .def_readonly("valuable", &RockState::valuable)
      .def_readonly("collected", &RockState::collected);

  py::class_<RockSample>(m, "RockSample", "RockSample(n, k), the classic POMCP benchmark.")
      .def(py::init<int, int, double, uint64_t>(), py::arg("size") = 7, py::arg("rocks") = 8,
           py::arg("half_efficiency_distance") = 20.0, py::arg("layout_seed") = 0)
      .def("sample_initial",
           [](const RockSample& self, Rng& rng) {
             RockState s;
             self.sample_initial(s, rng);
             return s;
           },
           py::arg("rng"))
      .def("step",
           [](const RockSample& self, RockState& s, int action, Rng& rng) {
             if (action < 0 || action >= self.num_actions())
               throw py::value_error("action: " + std::to_string(action) + " is out of range");
             const StepResult r = self.step(s, action, rng);
             return py::make_tuple(r.observation, r.reward, r.terminal);
           },
           py::arg("state"), py::arg("action"), py::arg("rng"))
      .def_property_readonly("num_actions", &RockSample::num_actions)
      .def_property_readonly("num_rocks", &RockSample::num_rocks)
      .def("discount", &RockSample::discount, py::arg("action"));
  bind_planner<RockSample>(m, "RockSamplePlanner", "POMCP over RockSample.");

  m.def("run_agr_episodes", &run_episodes<AgrModel>, py::arg("model"), py::arg("params"),
        py::arg("simulations"), py::arg("time_limit"), py::arg("seeds"), py::arg("max_steps"),
        "Run one planner episode per seed natively; returns one dict per episode.");
  m.def("run_rocksample_episodes", &run_episodes<RockSample>, py::arg("model"), py::arg("params"),
        py::arg("simulations"), py::arg("time_limit"), py::arg("seeds"), py::arg("max_steps"));
  m.def(
      "evaluate_fixed_policy",
      [](const AgrModel& model, const std::string& policy, long episodes, uint64_t seed,
         int max_steps, bool shaped) {
        const FixedPolicy which = parse_policy(policy);
        PolicyStats s;
        {
          py::gil_scoped_release release;
          s = evaluate_fixed_policy(model, which, episodes, seed, max_steps, shaped);
        }
        py::dict out;
        out["episodes"] = s.episodes;
        out["mean"] = s.mean;
        out["standard_error"] = s.standard_error;
        out["mean_length"] = s.mean_length;
        out["terminated_fraction"] = s.terminated_fraction;
        return out;
      },
      py::arg("model"), py::arg("policy"), py::arg("episodes"), py::arg("seed"),
      py::arg("max_steps") = 100, py::arg("shaped") = false,
      "Mean discounted return of a fixed policy (spec §10).");
}
