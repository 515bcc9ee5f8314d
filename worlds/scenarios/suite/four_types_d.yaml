# Four hotel types, none with a part of its own; the worker builds D (red + black):
# black and yellow are missing. One mounted red leaves A and D; the assistant must
# not bring dark green (A, C) or orange (B, C).
scenario: four_types_d
world: workshop_4types
tree: assist
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: D
inventory: [red, purple, magenta, bright_green, orange, dark_green]
seed: 1
faults: false
limits: {sim_seconds: 1500}
