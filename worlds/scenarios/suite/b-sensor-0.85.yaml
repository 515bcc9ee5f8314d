# Suite scenario: type B, orange and yellow missing, sensor α = 0.85.
# Type B; missing: yellow, orange.
scenario: b-sensor-0.85
world: workshop
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle, accuracy: 0.85}
hotel_type: B
inventory: [bright_green, dark_green, magenta, purple, red, black]
seed: 1
faults: false
limits: {sim_seconds: 1500}
