"""Scenes: packing one cluster (cluster_packing), a periodic scene of clusters from a preset
(scene_builder), and small hand-built scenes for the tests and checks (hand_built_scenes)."""
