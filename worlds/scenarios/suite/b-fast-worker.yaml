# Suite scenario: type B, yellow and black missing, a fast worker (6 s a step).
# Type B; missing: yellow, black.
scenario: b-fast-worker
world: worlds/workshop-fast-worker.yaml
tree: assist
# Load-independent planner setting (issue 15): a budget in simulations, a fixed charge.
planner: {name: bayes-rage, simulations: 65536, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: B
inventory: [bright_green, dark_green, magenta, purple, red, orange]
seed: 1
faults: false
limits: {sim_seconds: 1500}
