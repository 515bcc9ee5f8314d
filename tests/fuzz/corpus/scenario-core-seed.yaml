# expect: must be at most
# validated, then the run failed in the native core (fuzzing, issue 16); refused since the shared ranges
scenario: archetypal
world: workshop
tree: assist
planner: {name: rage, simulations: 65536, time_limit: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
faults: false
seed: 18446744073709551616
limits: {sim_seconds: 3}
