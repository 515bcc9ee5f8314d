# Suite scenario: most parts missing: of type A only red is on the table.
# Type A; missing: bright_green, dark_green, magenta, purple, yellow.
scenario: a-most-missing
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red]
seed: 1
faults: false
limits: {sim_seconds: 1500}
