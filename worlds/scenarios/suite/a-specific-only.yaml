# Suite scenario: only parts specific to type A missing (dark green, red).
# Type A; missing: dark_green, red.
scenario: a-specific-only
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [bright_green, magenta, purple, yellow, black, orange]
seed: 1
faults: false
limits: {sim_seconds: 1500}
