"""The YADE-side library, grouped by what it owns: law/ (the contact law and its dashpots),
scene/ (packing and scenes), run/ (one sheared run), checks/ (pair checks, time-step stability),
sweeps/ (tables, executors, planner), bench/ (benchmarks), cli/ (the entry scripts' side).

Entry scripts in yade_scripts/ are thin wrappers over cli/ and bench/; nothing here imports them."""
