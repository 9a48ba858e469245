"""Sweep tables (tables), what runs them (executors) and what they cost (planner)."""
