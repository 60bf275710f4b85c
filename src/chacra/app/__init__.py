"""Application services: the jobs behind the command line and the web designer.

These read and write files; everything below them is pure.
"""

from chacra.app.jobs import (
    SimulationOutputs,
    design_to_file,
    simulate_to_files,
    verify_dynamics_files,
    verify_files,
)

__all__ = ["SimulationOutputs", "design_to_file", "verify_dynamics_files", "simulate_to_files", "verify_files"]
