# Suite scenario: the archetypal situation with faults injected: grasps slip (0.15), paths blocked (0.2), camera frames lost (0.1).
# Type A; missing: dark_green, yellow.
scenario: archetypal-faults
world: worlds/workshop-faults.yaml
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: true
limits: {sim_seconds: 1500}
