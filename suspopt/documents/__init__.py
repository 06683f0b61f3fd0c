"""The result folder's documents as typed models, below the study (which writes them)
and the report (which reads them back through the same models): ``results.json``
(:mod:`.results`, its fields listed in docs/getting-started.md), ``report_data.json``
(:mod:`.report_data`), the registry of the report's model sections (:mod:`.sections`)
and the recorder interface that a run's result folder and a sweep's store implement
(:mod:`.recorder`)."""
