# expect: outside the search path
scenario: s
world: /etc/passwd
hotel_type: A
