"""File formats: one module per format (description TOML, WAMIT, Capytaine)."""
