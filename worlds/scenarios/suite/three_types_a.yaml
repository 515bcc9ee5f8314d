# The 3-type world, the worker builds A: the archetypal inventory (yellow, dark green
# and black missing). Dark green is shared by A and C, so it may be brought as soon as
# B is ruled out; red tells A from C.
scenario: three_types_a
world: workshop_3types
tree: assist
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {sim_seconds: 1500}
