"""The YADE-side library: contact law, bond registry, packing, shear runs, checks, sweeps.

Entry scripts in yade_scripts/ are thin wrappers over these modules; nothing here imports them."""
