"""The library side of each entry script yade_scripts/<name>.py, under the same name (the
benchmarks' are in bench/): argument checks, exit codes, progress."""
