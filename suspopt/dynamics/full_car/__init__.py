"""Full-vehicle ride: the 7-DOF model (heave, pitch, roll, four wheel hops) and seed
003's 8-DOF model with a driver seat, built from the :class:`~suspopt.dynamics.vehicle.Vehicle`
record (:mod:`.model`); its modes and the flat-ride check (:mod:`.modal`), exact
time-domain runs over a bump or a random road (:mod:`.time_response`) and the
frequency responses and spectral RMS on an ISO 8608 road (:mod:`.frequency_response`).
"""
