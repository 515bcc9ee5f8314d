# Suite scenario: the archetypal situation with a slower worker (a step every 30 s).
# Type A; missing: dark_green, yellow.
scenario: archetypal-slow-worker
world: worlds/workshop-slow-worker.yaml
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {sim_seconds: 2400}
