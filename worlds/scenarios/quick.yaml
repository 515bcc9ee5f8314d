# A short run for tests and for trying the dashboard: the archetypal set-up (type A;
# yellow, dark green and black missing) with a small planner budget in simulations and
# a fixed charge per decision, so a seed fixes the run and it takes well under a minute.
scenario: quick
world: ../workshop.yaml
tree: assist
planner: {name: rage, simulations: 2048, time_limit: 0, charge: 0.5}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {sim_seconds: 400}
