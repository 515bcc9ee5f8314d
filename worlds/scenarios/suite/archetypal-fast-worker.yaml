# Suite scenario: the archetypal situation with a faster worker (a step every 6 s instead of 12.5 s).
# Type A; missing: dark_green, yellow.
scenario: archetypal-fast-worker
world: worlds/workshop-fast-worker.yaml
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {sim_seconds: 1500}
