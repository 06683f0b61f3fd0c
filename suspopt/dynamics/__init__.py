"""Vehicle dynamics: ride, roll and pitch, braking, strut loads, the height adjuster.

Small physics functions with physical argument names (units in the docstrings) that
take CasADi symbols or floats alike, so one expression serves the NLP and the
verification; simulations that verify the condensed forms.
"""
