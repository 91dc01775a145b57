# expect: limits.max_steps = 0: must be in [1, 2^53 = 9007199254740992]
# expect: limits.max_rows = 18446744073709551615: must be in [1, 2^53 = 9007199254740992]
limits: {max_steps: 0, max_rows: 18446744073709551615}
