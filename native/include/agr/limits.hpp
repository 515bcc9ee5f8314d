// The ranges of every number the core takes, declared once.
//
// The core checks its inputs against this table (AgrModel's constructor, the planner's
// budget and belief size) and raises std::invalid_argument naming the field, so no
// value can reach arithmetic that overflows or a loop that never ends. The bindings
// expose the table (agr._native.limits()), and the world, tree and scenario schemas
// take their bounds for these fields from it: validation and the core use the same
// limits. Names are the fields' paths in the files people write.
#pragma once

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace agr {

struct Limit {
  const char* name;
  double lo;
  double hi;
  bool lo_open = false;  // the range excludes lo
  bool hi_open = false;  // the range excludes hi
  bool integer = false;

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lo_open ? v <= lo : v < lo) return false;
    if (hi_open ? v >= hi : v > hi) return false;
    return !integer || v == std::floor(v);
  }
  std::string describe() const {
    auto num = [](double x) {
      std::string s = std::to_string(x);
      s.erase(s.find_last_not_of('0') + 1);
      if (!s.empty() && s.back() == '.') s.pop_back();
      return s;
    };
    return std::string("must lie in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
  }
};

constexpr double kMaxMagnitude = 1e6;        // rewards and shaping terms
constexpr double kMaxBudget = 16777216.0;    // 2^24: simulations, horizon
constexpr double kMaxParticles = 1048576.0;  // 2^20: a belief of ~250 MB
constexpr double kMaxSeconds = 3600.0;       // a decision's time limit, an action's duration
constexpr double kMaxWorkerDecisions = 1000.0;  // worker decisions during one robot action

inline constexpr std::array<Limit, 18> kLimits{{
    {"hotel.model.accuracy", 0.5, 1.0},
    {"hotel.model.expertise", 0.0, 1.0},
    {"hotel.model.pause", 0.0, 1.0},
    {"hotel.model.bring_success", 0.0, 1.0},
    {"hotel.model.bring_lost", 0.0, 1.0},
    {"hotel.model.discount", 0.0, 1.0, true, false},
    {"hotel.model.horizon", 1.0, kMaxBudget, false, false, true},
    {"hotel.model.entropy_threshold", 0.0, 1.0, true, true},
    {"hotel.model.assembled_floor", 0.0, 1.0, true, true},
    {"hotel.model.rewards", -kMaxMagnitude, kMaxMagnitude},  // each reward
    {"hotel.model.shaping.weight", 0.0, kMaxMagnitude},
    {"hotel.model.shaping", -kMaxMagnitude, kMaxMagnitude},  // each other shaping term
    {"hotel.model.timing.pace", 0.1, kMaxSeconds},           // (0 in the core: untimed)
    {"hotel.model.timing", 0.0, kMaxSeconds},                // each action's duration
    {"hotel.model.timing.decisions", 0.0, kMaxWorkerDecisions},  // duration / pace
    {"planner.simulations", 1.0, kMaxBudget, false, false, true},
    {"planner.particles", 0.0, kMaxParticles, false, false, true},  // 0: as many as simulations
    {"planner.time_limit", 0.0, kMaxSeconds},                    // 0: no limit
}};

inline const Limit& limit(const std::string& name) {
  for (const Limit& l : kLimits)
    if (name == l.name) return l;
  throw std::logic_error("no limit named " + name);  // a bug in the core
}

// Raise std::invalid_argument("FIELD: must lie in [lo, hi], got V") unless v is in range.
inline void check_limit(const std::string& name, double v, const std::string& field = "") {
  const Limit& l = limit(name);
  if (!l.contains(v))
    throw std::invalid_argument((field.empty() ? name : field) + ": " + l.describe() + ", got " +
                                std::to_string(v));
}

// A planner's budget: simulations (0 with a time limit: as many as fit) and seconds.
inline void check_budget(long simulations, double time_limit) {
  if (simulations != 0 || time_limit == 0.0) check_limit("planner.simulations", static_cast<double>(simulations));
  check_limit("planner.time_limit", time_limit);
}

}  // namespace agr
