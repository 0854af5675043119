"""Python tools around the VehicleBridge FMU: the one step-by-step FMU driver (fmu), exact event
times of the prescribed averaged motion (kinematics), scenario files and their runner
(scenario), the paper's cases (cases), parameter sweeps (sweep), braking controllers
(braking_law, controllers, cosim), the paper's figures (figures) and the `vbi` command (cli)."""

__version__ = "0.2.0"
