"""The coupled ship-roll and load-swing model: descriptions, equations, integrator, linearisation."""
