"""Stage 2 -- solvers: static Newton with load stepping, generalized-alpha dynamics (with its compiled step),
eigen analysis, and the band LU they share. Each takes a model and returns a typed result; none writes files.
"""
