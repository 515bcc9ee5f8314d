# expect: must be at most
# validated, then the run failed in the native core (fuzzing, issue 16); refused since the shared ranges
scenario: archetypal
world: workshop
tree: assist
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
planner: {name: rage, simulations: 1024, time_limit: 0, charge: 1e308}
limits: {sim_seconds: 3}
