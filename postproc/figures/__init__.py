"""One script per figure of the paper; each reads run folders only (see common.py)."""
