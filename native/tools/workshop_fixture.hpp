// The deployed model as C++ data, for the native tools (benchmark driver, sanitizer
// tests) that run without Python: the hotel section of worlds/workshop.yaml with its
// eight boxes in storage, as agr.plugins.pomdp.describe builds it for a scenario run.
// A copy by hand, kept equal to the file's model (49 s deliveries and 2 % lost boxes: a
// lost box makes the dead ends of rule dead_end_rollouts, a third of a search's cost
// without it). The benchmark of record is `agr bench speed`, which reads the world file.
#pragma once

#include "agr/agr_model.hpp"

namespace agr::tools {

inline HotelDescription workshop_description() {
  HotelDescription d;
  d.set_profile(Profile::Assist);
  d.part_names = {"bright_green", "dark_green", "magenta", "purple",
                  "red",          "yellow",     "black",   "orange"};
  d.type_names = {"A", "B"};
  d.types = {{0, 1, 2, 3, 4, 5}, {0, 2, 3, 5, 6, 7}};
  d.accuracy = 0.95;
  d.expertise = 0.9;
  d.pause = 0.25;
  d.bring_success = 1.0;
  d.timing.pace = 12.5;
  d.timing.perceive = 2.1;
  d.timing.inspect_type = 2.1;
  d.timing.inspect_inventory = 2.1;
  d.timing.bring = 49.0;
  d.bring_lost = 0.02;
  d.rewards.perceive = -0.1;
  d.rewards.inspect_type = -0.1;
  d.rewards.inspect_type_ambiguous = -0.2;
  d.rewards.inspect_inventory = -0.1;
  d.rewards.bring_anticipated = 2.0;
  d.rewards.bring_unused = -10.0;
  d.storage_parts = {0, 1, 2, 3, 4, 5, 6, 7};
  return d;
}

// The small hotel of the published experiment (worlds/small_hotel.yaml) at α = 0.85.
inline HotelDescription small_hotel_description() {
  HotelDescription d;
  d.set_profile(Profile::Ecmr2025);
  d.part_names = {"green", "blue", "magenta", "purple", "red"};
  d.type_names = {"A", "B"};
  d.types = {{0, 1, 2, 3}, {0, 2, 3, 4}};
  d.accuracy = 0.85;
  return d;
}

}  // namespace agr::tools
