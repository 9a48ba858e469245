"""One sheared run: its resolved configuration (run_config), the run itself (shear_run), what it
records (shear_state, vtk_files), its energy account (energy_balance) and provenance."""
