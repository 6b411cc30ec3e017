"""The hull and its hydrodynamics: offsets, hydrostatics and levers, the BEM database."""
