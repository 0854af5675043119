"""A braking controller as an FMI 2.0 Co-Simulation FMU of its own (pythonfmu).

Build (vbi.cosim.build_controller, i.e. `vbi cosim`, does it when the FMU is missing or older
than this file); it is not imported by the package (in the FMU, braking_law is top-level):

    .venv/bin/pythonfmu build -f python/vbi/brake_controller_fmu.py python/vbi/braking_law.py \
        --handle-state -d out/controller

Inputs vehicle_x, vehicle_v (the bridge FMU's vehicle.x, vehicle.v: pythonfmu names cannot
hold brackets, so dots became underscores); outputs a0 and a0_slope (the command at the current
time and its slope over the next step, for the bridge FMU's fmi2SetRealInputDerivatives),
event (Boolean: flips from false to true when braking starts), indicator (m; the event
indicator, braking starts when it reaches 0). In a Gauss-Seidel master the bridge steps first;
the controller's doStep(t, h) then reads the measurement at t + h and sets its outputs for
t + h. The internal state (braking, stopped, the command) is held in variables, so
fmi2GetFMUstate / fmi2SetFMUstate (--handle-state) roll it back exactly.
"""
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

from braking_law import StopAtTarget


class BrakeController(Fmi2Slave):
    author = "VehicleBridge tools"
    description = "Stops the front axle at x_target with deceleration and jerk limits"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.x_target = 100.0
        self.a_brake = 3.0
        self.a_max = 6.0
        self.j_max = 5.0
        self.control_dt = 0.01
        self.vehicle_x = 0.0
        self.vehicle_v = 0.0
        self.a0 = 0.0
        self.a0_slope = 0.0
        self.event = False
        self.indicator = 0.0
        self.braking = False
        self.stopped = False
        self.a_cmd = 0.0
        self.t_last = 0.0
        for name in ("x_target", "a_brake", "a_max", "j_max", "control_dt"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable))
        for name in ("vehicle_x", "vehicle_v"):
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        for name in ("a0", "a0_slope", "indicator"):
            self.register_variable(Real(name, causality=Fmi2Causality.output))
        self.register_variable(Boolean("event", causality=Fmi2Causality.output))
        self.register_variable(Boolean("braking", causality=Fmi2Causality.local))
        self.register_variable(Boolean("stopped", causality=Fmi2Causality.local))
        self.register_variable(Real("a_cmd", causality=Fmi2Causality.local))
        self.register_variable(Real("t_last", causality=Fmi2Causality.local))

    def _law(self) -> StopAtTarget:
        law = StopAtTarget(self.x_target, self.a_brake, self.a_max, self.j_max)
        law.braking, law.stopped = bool(self.braking), bool(self.stopped)
        law.a, law.slope = float(self.a_cmd), float(self.a0_slope)
        return law

    def _update(self, t: float) -> None:
        law = self._law()
        self.a0, self.a0_slope = law.update(t, self.vehicle_x, self.vehicle_v, t - self.t_last,
                                            self.control_dt)
        self.braking, self.stopped, self.a_cmd, self.t_last = (law.braking, law.stopped, law.a,
                                                                t)
        self.event = law.braking
        self.indicator = law.indicator(self.vehicle_x, self.vehicle_v)

    def exit_initialization_mode(self):
        self.t_last = 0.0
        self._update(0.0)

    def do_step(self, current_time, step_size):
        self._update(current_time + step_size)
        return True
