"""The drained compaction-front theory as a model (`model: front`, docs/physics.md §4)."""

from liqsim.front.calibration import DeltaPhiFit, fit_delta_phi, load_calibration
from liqsim.front.run import FrontRun, resolve_front_spec, run_front
from liqsim.front.theory import Profile, Trajectory, trajectory

__all__ = [
    "DeltaPhiFit",
    "FrontRun",
    "Profile",
    "Trajectory",
    "fit_delta_phi",
    "load_calibration",
    "resolve_front_spec",
    "run_front",
    "trajectory",
]
