"""Constraint models per suspension type, the continuation solver and the metrics."""
