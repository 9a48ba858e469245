"""Benchmarks of the YADE side (timed, never part of make test)."""
