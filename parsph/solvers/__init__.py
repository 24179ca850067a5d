"""Distributed linear solves with PETSc: options handling and the Krylov solver wrapper."""
from .options import apply_defaults, petsc, set_command_line  # noqa: F401
