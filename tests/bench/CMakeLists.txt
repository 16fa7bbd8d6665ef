# Benchmarks (Google Benchmark); not tests.
