# Four hotel types; the worker builds B (black + orange) with nothing missing: the
# assistant should bring nothing at all.
scenario: four_types_b
world: workshop_4types
tree: assist
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: B
inventory: [bright_green, magenta, purple, yellow, black, orange]
seed: 1
faults: false
limits: {sim_seconds: 1500}
