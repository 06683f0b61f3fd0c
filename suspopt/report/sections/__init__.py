"""The report's sections, one module per concern: the results' (summary, variables,
targets, solver), the corners' (hardpoints, drawings, kinematic curves) and the model
sections' builders (attached to their registration in :mod:`suspopt.documents.sections`).
"""
