# Benchmarks: one executable per target, added by the issues that set a speed goal.
