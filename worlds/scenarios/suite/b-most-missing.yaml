# Suite scenario: most parts missing: of type B only orange is on the table (and dark green, an A part).
# Type B; missing: bright_green, magenta, purple, yellow, black.
scenario: b-most-missing
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: B
inventory: [orange, dark_green]
seed: 1
faults: false
limits: {sim_seconds: 1500}
