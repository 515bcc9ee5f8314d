# expect: must be greater than 0
scenario: s
world: workshop
hotel_type: A
limits: {sim_seconds: -1e308}
