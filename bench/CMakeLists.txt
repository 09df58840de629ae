# Benchmarks (not tests): each prints its figures; see bench/README.md.
