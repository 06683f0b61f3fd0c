"""The study file, one pydantic model per table, by domain: :mod:`.study` (the root),
:mod:`.vehicle`, :mod:`.axle`, :mod:`.brakes`, :mod:`.ride`, :mod:`.adjuster`,
:mod:`.targets`, :mod:`.sweep`. Each numeric field that is a study input says so
(:class:`suspopt.validation.InputMeta`): :mod:`suspopt.study.registry` makes the inputs
from them."""
