"""File formats, one module per format: description TOML, hull offsets, our hydrodynamic database (npz),
capability tables (JSON), WAMIT output and Capytaine datasets.  Each reads into and writes from the core's own
types; every defect of a file is a one-line InputError naming the file."""
