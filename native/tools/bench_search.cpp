// A native benchmark driver: one search from the initial belief of the deployed model
// (or the small hotel), timed in-process. For profiling (perf record -g on a
// RelWithDebInfo build, see native/CMakeLists.txt) and for quick A/B runs of the core
// without the interpreter; `agr bench speed` is the benchmark of record.
//
//   agr_bench [--world workshop|small] [--planner rage|pomcp] [--sims N] [--threads T]
//             [--decisions D] [--seed S]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "agr/agr_model.hpp"
#include "agr/pomcp.hpp"
#include "workshop_fixture.hpp"

using namespace agr;

int main(int argc, char** argv) {
  std::string world = "workshop", planner = "rage";
  long sims = 65536;
  int decisions = 3;
  uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* value = argv[i + 1];
    if (key == "--world") world = value;
    else if (key == "--planner") planner = value;
    else if (key == "--sims") sims = std::atol(value);
    else if (key == "--decisions") decisions = std::atoi(value);
    else if (key == "--seed") seed = std::strtoull(value, nullptr, 10);
    else {
      std::fprintf(stderr, "error: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  const AgrModel model(world == "small" ? tools::small_hotel_description()
                                        : tools::workshop_description());
  SearchParams params;
  params.shaping = params.pgs_rollouts = planner == "rage";
  Pomcp<AgrModel> search(model, params, seed);
  Rng env(seed + 1);
  AgrState truth;
  model.sample_initial(truth, env);
  search.reset(sims);
  double seconds = 0.0;
  long total = 0;
  for (int t = 0; t < decisions; ++t) {
    Diagnostics d;
    const auto start = std::chrono::steady_clock::now();
    const int action = search.plan(sims, 0.0, &d);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    total += d.simulations;
    std::printf("decision %d: action %d, %ld simulations, %zu nodes, %.3f s\n", t, action,
                d.simulations, d.tree_nodes, d.seconds);
    const StepResult r = model.step(truth, action, env);
    if (r.terminal || !search.update(action, r.observation)) break;
  }
  std::printf("%s %s: %.0f simulations/s\n", world.c_str(), planner.c_str(), total / seconds);
  return 0;
}
