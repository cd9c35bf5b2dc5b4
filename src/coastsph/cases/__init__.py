"""Built-in cases: one documented TOML file each (``coastsph cases`` lists them)."""
