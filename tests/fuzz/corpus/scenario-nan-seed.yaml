# expect: expected an integer
scenario: s
world: workshop
hotel_type: A
seed: .nan
