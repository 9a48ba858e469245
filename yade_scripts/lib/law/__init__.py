"""The contact law: YADE's cohesive-frictional law configured as the paper's (contact_law), the
bond dashpots it lacks (dashpots), the bonds' bookkeeping (bond_registry) and the bond network's
critical time step (bond_network)."""
