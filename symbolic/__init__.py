"""ancfgen.symbolic: SymPy derivations of element variants (spec -> kernel IR -> rendered files).

Installed as a subpackage of ancfgen (the folder is ``symbolic/`` at the repository top level) so that
the generic name cannot collide with another distribution's ``symbolic`` module.
"""
