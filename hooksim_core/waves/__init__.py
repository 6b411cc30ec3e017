"""Seaways: spectra, spreading, realisations, the equivalent wave, linear responses, input synthesis."""
