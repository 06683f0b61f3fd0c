"""Quantities beyond the kinematic metrics, one module per model family.

Each module calls :func:`suspopt.optimise.quantities.register` at import; the registry
imports every module here before it is read, so a new family is one new file.
"""
