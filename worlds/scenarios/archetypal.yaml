# The paper's archetypal assistance scenario: the worker builds type A; red, purple,
# magenta, orange and bright green are in the inventory; yellow, dark green and black
# are missing. A good assistant brings yellow and dark green, and never black.
scenario: archetypal
world: ../workshop.yaml
tree: assist
# bayes-rage: RAGE's search from the exact posterior (README, "Decision quality"). On this
# scenario's compute curve it brought no part already there and no part of type B at
# 4096 and 65 536 simulations (20 seeds each), where RAGE wasted a delivery in 4 to 5
# runs of 20; the worker waited as long (README, "The assistance scenario").
planner: {name: bayes-rage, simulations: 65536, time_limit: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {sim_seconds: 1500}
