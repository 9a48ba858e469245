"""Checks of the model against theory: pair collisions (pair_checks, dashpot_pair_checks) and
the stability of the time step (stability)."""
