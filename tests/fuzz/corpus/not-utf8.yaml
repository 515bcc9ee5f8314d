# expect: not UTF-8
scenario: café
