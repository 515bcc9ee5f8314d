# The paper's archetypal assistance scenario: the worker builds type A; red, purple,
# magenta, orange and bright green are in the inventory; yellow, dark green and black
# are missing. A good assistant brings yellow and dark green, and never black.
scenario: archetypal
world: ../workshop.yaml
tree: assist
planner: {name: rage, simulations: 65536, time_limit: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {sim_seconds: 1500}
