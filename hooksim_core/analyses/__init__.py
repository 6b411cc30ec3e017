"""Analyses over many realisations: capability search and tables, RAOs, DAF, decay, results, plots."""
