"""Study files: schema and loader, the runner, verification and the result record."""
