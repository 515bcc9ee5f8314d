# expect: unknown perception plugin 'orcale'
scenario: s
world: workshop
hotel_type: A
perception: {plugin: orcale}
