// A native benchmark driver: one search from the initial belief of the deployed model
// (or the small hotel), timed in-process. For profiling (perf record -g on a
// RelWithDebInfo build, see native/CMakeLists.txt) and for quick A/B runs of the core
// without the interpreter; `agr bench speed` is the benchmark of record.
//
//   agr_bench [--world workshop|small] [--planner rage|pomcp] [--sims N] [--threads T]
//             [--decisions D] [--seed S] [--rule-off NAME]...   (a rule of kRuleTable off)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <ctime>
#include <vector>

#include "agr/agr_model.hpp"
#include "agr/pomcp.hpp"
#include "workshop_fixture.hpp"

using namespace agr;

int main(int argc, char** argv) {
  std::string world = "workshop", planner = "rage";
  long sims = 65536;
  int decisions = 3;
  int threads = 1;
  uint64_t seed = 1;
  std::vector<std::string> rules_off;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* value = argv[i + 1];
    if (key == "--world") world = value;
    else if (key == "--planner") planner = value;
    else if (key == "--sims") sims = std::atol(value);
    else if (key == "--decisions") decisions = std::atoi(value);
    else if (key == "--seed") seed = std::strtoull(value, nullptr, 10);
    else if (key == "--threads") threads = std::atoi(value);
    else if (key == "--rule-off") rules_off.emplace_back(value);
    else {
      std::fprintf(stderr, "error: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  HotelDescription description = world == "small" ? tools::small_hotel_description() : tools::workshop_description();
  for (const auto& name : rules_off) {
    bool found = false;
    for (const auto& rule : kRuleTable) {
      if (name == rule.name) {
        description.rules.*rule.field = false;
        found = true;
      }
    }
    if (!found) {
      std::fprintf(stderr, "error: no rule %s\n", name.c_str());
      return 2;
    }
  }
  const AgrModel model(description);
  SearchParams params;
  params.shaping = params.pgs_rollouts = planner == "rage";
  params.threads = threads;
  Pomcp<AgrModel> search(model, params, seed);
  Rng env(seed + 1);
  AgrState truth;
  model.sample_initial(truth, env);
  search.reset(sims);
  // Wall seconds and CPU seconds of the process (all search threads) spent in plan():
  // the per-core rate is simulations per CPU second, which a shared machine does not
  // halve the way it halves the wall-clock rate.
  auto cpu_now = [] {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  double seconds = 0.0, cpu = 0.0;
  long total = 0;
  for (int t = 0; t < decisions; ++t) {
    Diagnostics d;
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = cpu_now();
    const int action = search.plan(sims, 0.0, &d);
    cpu += cpu_now() - cpu_start;
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    total += d.simulations;
    std::printf("decision %d: action %d, %ld simulations (%ld root visits reused), %zu nodes, %.3f s\n",
                t, action, d.simulations, d.reused_visits, d.tree_nodes, d.seconds);
    const StepResult r = model.step(truth, action, env);
    if (r.terminal) break;
    const auto update_start = std::chrono::steady_clock::now();
    const bool kept = search.update(action, r.observation);
    std::printf("  update: %zu particles, %.3f s\n", search.particles().size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - update_start).count());
    if (!kept) break;
  }
  std::printf("%s %s: %.0f simulations/s, %.0f simulations per CPU second\n", world.c_str(),
              planner.c_str(), total / seconds, total / cpu);
  return 0;
}
