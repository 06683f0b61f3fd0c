"""Batch sweeps: the plan of points, their evaluation (batched, or one NLP a point), the
SQLite store a killed sweep resumes from, the run on a pool or Dask, and the plots."""
