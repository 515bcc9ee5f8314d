# expect: is not allowed
hotel: !!python/object/apply:os.system [echo pwned]
