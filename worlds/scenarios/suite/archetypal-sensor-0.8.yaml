# Suite scenario: the archetypal situation with a poorer sensor (α = 0.8 for the oracle and the planner).
# Type A; missing: dark_green, yellow.
scenario: archetypal-sensor-0.8
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle, accuracy: 0.8}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {sim_seconds: 1500}
