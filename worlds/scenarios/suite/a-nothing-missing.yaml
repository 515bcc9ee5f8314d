# Suite scenario: nothing is missing: every part of type A is on the table; a good assistant brings nothing.
# Type A; missing: none.
scenario: a-nothing-missing
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [bright_green, dark_green, magenta, purple, red, yellow, black, orange]
seed: 1
faults: false
limits: {sim_seconds: 1500}
