"""Python tools around dist/VehicleBridge.fmu: a step-by-step FMU driver (fmu), exact event
times of the prescribed averaged motion (kinematics) and the scenario runner (scenario)."""
