"""Benchmarks of the YADE-free side (timed, never part of make test): make bench-figures, make bench-fragments."""
