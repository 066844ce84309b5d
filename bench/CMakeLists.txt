# Benchmarks print figures (particle-steps per second, cell updates per second, peak memory);
# they are never timed assertions. Added by the solver issues.
