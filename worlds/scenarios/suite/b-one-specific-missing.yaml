# Suite scenario: one part missing, specific to type B (black): bring it only once the type is known.
# Type B; missing: black.
scenario: b-one-specific-missing
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: B
inventory: [bright_green, dark_green, magenta, purple, red, yellow, orange]
seed: 1
faults: false
limits: {sim_seconds: 1500}
