"""Post-processing of the crushable-cluster shear study (importable without YADE)."""
