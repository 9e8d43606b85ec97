"""Co-simulation with the cutting FMU: fmpy slaves and a master loop closing the actuator loop outside.

The cutting FMU's ``actuator_displacement_x/y`` and ``actuator_velocity_x/y``
at a communication point are the sensed motion at the middle of the internal
step the next doStep takes, predicted from the state and the held forces:
exactly what the kernel's internal controller reads. A master that, at every
communication point, reads them, computes the controller's force and sets
``actuator_force_x/y`` before the doStep (a Gauss-Seidel step, the
controller acting without delay) therefore reproduces the native closed loop
of :func:`spindlekit.simulate.milling` with that controller in an
:class:`~spindlekit.components.Actuator` when it communicates at every
internal step. A coarser communication step holds the force over several
internal steps (a sampled controller, sampled at the communication rate);
a master that passes the force of the previous communication point (a
Jacobi step with a controller FMU without feedthrough) adds a delay of one
communication step. The controller FMU of :func:`spindlekit.fmu.export_controller`
has direct feedthrough, so :func:`close_loop` connects it Gauss-Seidel too.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from spindlekit.errors import NotFoundError


def _fmu3_slave():
    from fmpy.fmi3 import FMU3Slave

    class FMU3(FMU3Slave):
        """fmpy's FMI 3.0 slave under the FMI 2.0 names a master loop uses."""

        def setReal(self, vr, values):
            return self.setFloat64(vr, values)

        def getReal(self, vr):
            return self.getFloat64(vr)

        def setInteger(self, vr, values):
            return self.setInt64(vr, values)

        def getInteger(self, vr):
            return self.getInt64(vr)

    return FMU3


def _set(slave, variables: dict, values: dict) -> None:
    for name, value in values.items():
        if name not in variables:
            raise NotFoundError(f"fmu.instance: parameter 'start_values': the FMU has no variable {name!r}")
        v = variables[name]
        if v.type == "Boolean":
            slave.setBoolean([v.valueReference], [bool(value)])
        elif v.type in ("Integer", "Int64"):
            slave.setInteger([v.valueReference], [int(value)])
        else:
            slave.setReal([v.valueReference], [float(value)])


class instance:
    """An fmpy co-simulation slave of an FMU in step mode, as a context manager.

    ``with instance("cut.fmu", start_values={"axial_depth": 1e-3}) as slave:``
    gives an fmpy ``FMU2Slave`` (or ``FMU3Slave`` with ``setReal``/``getReal``/
    ``setInteger``/``getInteger`` mapped to the FMI 3.0 calls), instantiated,
    initialised at ``start_time`` with the start values set, and
    ``slave.vr[name]`` the value references; it is terminated and freed at the
    end. ``log`` receives ``(status, message)`` of the FMU's log messages;
    ``debug`` also asks for its informational ones (FMI ``loggingOn``), such
    as the form of the state update the cutting model chose.
    ``directory``: an already extracted FMU (instances of one directory share
    its loaded library); by default the FMU is extracted to a temporary folder.
    """

    def __init__(self, path: str | Path, start_values: dict | None = None, start_time: float = 0.0,
                 instance_name: str = "instance", log: Callable[[int, str], None] | None = None,
                 directory: str | Path | None = None, debug: bool = False):
        self.path = Path(path)
        self.start_values = dict(start_values or {})
        self.start_time = start_time
        self.instance_name = instance_name
        self.log = log
        self.given_directory = directory
        self.debug = debug

    def __enter__(self):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        md = read_model_description(str(self.path))
        self.directory = str(self.given_directory) if self.given_directory is not None else extract(str(self.path))
        common = dict(guid=md.guid, unzipDirectory=self.directory, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=self.instance_name)
        variables = {v.name: v for v in md.modelVariables}
        slave = None
        try:
            if md.fmiVersion == "2.0":
                slave = FMU2Slave(**common)
                self._callbacks = _fmi2_callbacks(self.log)  # kept alive as long as the instance
                slave.instantiate(callbacks=self._callbacks, loggingOn=self.debug)
                slave.setupExperiment(startTime=self.start_time)
                slave.enterInitializationMode()
            else:
                slave = _fmu3_slave()(**common)
                slave.instantiate(loggingOn=self.debug, logMessage=_fmi3_logger(self.log))
                slave.enterInitializationMode(startTime=self.start_time)
            _set(slave, variables, self.start_values)
            slave.exitInitializationMode()
        except Exception:
            if slave is not None and slave.component:
                slave.freeInstance()
            self._remove()
            raise
        slave.vr = {name: v.valueReference for name, v in variables.items()}
        slave.description = md
        self.slave = slave
        return slave

    def _remove(self) -> None:
        if self.given_directory is None:
            shutil.rmtree(self.directory, ignore_errors=True)

    def __exit__(self, *exc) -> None:
        try:
            self.slave.terminate()
        finally:
            self.slave.freeInstance()
            self._remove()


def _fmi2_callbacks(log):
    from fmpy import calloc, free
    from fmpy.fmi1 import printLogMessage
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE)

    def logger(component, instance_name, status, category, message):
        log(status, message.decode("utf-8"))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger if log is not None else printLogMessage)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    return callbacks


def _fmi3_logger(log):
    if log is None:
        return None

    def logger(environment, status, category, message):
        log(status, message.decode("utf-8"))

    return logger


@dataclass
class ClosedLoopResult:
    """The record of :func:`close_loop` at the communication points (the first row at the start)."""

    t: np.ndarray
    tool_tip: np.ndarray
    force: np.ndarray
    actuator_force: np.ndarray
    chatter_indicator: np.ndarray
    internal_steps: np.ndarray


def close_loop(path: str | Path, controller, stop_time: float, step_size: float | None = None, *,
               start_values: dict | None = None) -> ClosedLoopResult:
    """Co-simulate the cutting FMU with its actuator loop closed by a PD controller outside it.

    Parameters
    ----------
    path
        The cutting FMU (exported with ``control="external"`` to leave the loop to this master).
    controller
        A :class:`~spindlekit.components.PDController`, applied by this
        master in x and y (its zero-order-hold law over ``step_size``), or
        the path of a controller FMU (:func:`spindlekit.fmu.export_controller`)
        connected to the cutting FMU.
    stop_time
        End of the co-simulation, s.
    step_size
        Communication step, s; default one internal step at the start speed
        (with which the loop reproduces the native closed loop).
    start_values
        Start values of the cutting FMU (inputs, parameters).
    """
    from spindlekit.components import PDController

    with instance(path, start_values) as cut:
        if step_size is None:
            speed = cut.getReal([cut.vr["spindle_speed"]])[0]
            spr = cut.getInteger([cut.vr["steps_per_revolution"]])[0]
            step_size = 60.0 / (speed * spr)
        n = int(round(stop_time / step_size))
        sensed = [cut.vr[f"actuator_{q}_{d}"] for q in ("displacement", "velocity") for d in "xy"]
        recorded = [cut.vr[k] for k in ("tool_tip_x", "tool_tip_y", "force_x", "force_y", "chatter_indicator")]
        forces_in = [cut.vr["actuator_force_x"], cut.vr["actuator_force_y"]]
        rows, applied, steps = [], [], []
        if isinstance(controller, PDController):
            ad, bd, c, d = controller.discretise(step_size)
            z = np.zeros((2, ad.shape[0]))

            def law(u: float, v: float, axis: int) -> float:
                # the kernel's order: force from the state, then the state update
                force = d[0, 0] * u + d[0, 1] * v
                for a in range(ad.shape[0]):
                    force += c[0, a] * z[axis, a]
                if ad.shape[0]:
                    z[axis] = bd[:, 0] * u + bd[:, 1] * v + ad @ z[axis]
                return force

            for k in range(n + 1):
                ux, uy, vx, vy = cut.getReal(sensed)
                force = [law(ux, vx, 0), law(uy, vy, 1)]
                rows.append(cut.getReal(recorded))
                steps.append(cut.getInteger([cut.vr["internal_steps"]])[0])
                applied.append(force)
                if k == n:
                    break
                cut.setReal(forces_in, force)
                cut.doStep(currentCommunicationPoint=k * step_size, communicationStepSize=step_size)
        else:
            with instance(controller, instance_name="controller") as pd:
                inputs = [pd.vr[f"{q}_{d}"] for q in ("displacement", "velocity") for d in "xy"]
                outputs = [pd.vr["force_x"], pd.vr["force_y"]]
                for k in range(n + 1):
                    pd.setReal(inputs, cut.getReal(sensed))
                    force = pd.getReal(outputs)
                    rows.append(cut.getReal(recorded))
                    steps.append(cut.getInteger([cut.vr["internal_steps"]])[0])
                    applied.append(force)
                    if k == n:
                        break
                    cut.setReal(forces_in, force)
                    t = k * step_size
                    cut.doStep(currentCommunicationPoint=t, communicationStepSize=step_size)
                    pd.doStep(currentCommunicationPoint=t, communicationStepSize=step_size)
    rows = np.array(rows)
    return ClosedLoopResult(t=np.arange(n + 1) * step_size, tool_tip=rows[:, :2], force=rows[:, 2:4],
                            actuator_force=np.array(applied), chatter_indicator=rows[:, 4],
                            internal_steps=np.array(steps))
