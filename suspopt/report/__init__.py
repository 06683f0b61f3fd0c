"""Plots and report documents. Reads results; never solves anything itself."""
