"""Stage 5 -- study: one scene run end to end (``run``), parameter sweeps and their runners (``sweep``)."""
