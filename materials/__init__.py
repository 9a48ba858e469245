"""Parameter sets (TOML) and the code that turns them into YADE objects."""
