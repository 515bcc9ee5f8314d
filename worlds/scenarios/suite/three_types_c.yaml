# A third hotel type with no part of its own: the worker builds C (dark green from A,
# orange from B); yellow and dark green are missing, orange is on the table. Only the
# 'consistent' type rule can name C; a good assistant brings yellow and dark green,
# and never red or black.
scenario: three_types_c
world: workshop_3types
tree: assist
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: C
inventory: [purple, magenta, orange, bright_green, red]
seed: 1
faults: false
limits: {sim_seconds: 1500}
