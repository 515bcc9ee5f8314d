# Suite scenario: only shared parts missing (yellow, magenta).
# Type A; missing: magenta, yellow.
scenario: a-shared-only
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [bright_green, dark_green, purple, red, black, orange]
seed: 1
faults: false
limits: {sim_seconds: 1500}
