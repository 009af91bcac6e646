"""Stage 5 -- study: one scene run end to end (``run``), parameter sweeps and their runners (``sweep``), the model
set-ups that tests, reports and studies share (``models``) and the elastica reference (``elastica``)."""
