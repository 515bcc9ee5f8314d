# Suite scenario: only shared parts missing (purple, bright green).
# Type B; missing: bright_green, purple.
scenario: b-shared-only
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: B
inventory: [dark_green, magenta, red, yellow, black, orange]
seed: 1
faults: false
limits: {sim_seconds: 1500}
