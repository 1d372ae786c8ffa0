# expect: expected a mapping of keys, got nothing
