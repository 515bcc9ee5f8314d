# expect: unknown planner 'rgae'
scenario: s
world: workshop
hotel_type: A
planner: {name: rgae}
