"""Check a yawlab plant FMU with FMPy, the way an importing tool uses it.

Usage: python3 fmpy_check.py FMU TRACE_CSV

TRACE_CSV is a `maneuver` run's trace (every plant step recorded). Prints one JSON object:
- `problems`: what `fmpy.validation.validate_fmu` reports (empty: none);
- `replay`: for communication steps of 1 ms and 10 ms, the largest absolute difference
  between the FMU's outputs and the trace in x_m, y_m, yaw_rate_radps and the four wheel
  speeds, the FMU driven by the steering and torque commands of the trace (held over each
  communication step);
- `errors`: what bad calls returned (the FMI status) and logged;
- `state`: whether a saved FMU state, restored (in memory and serialized), repeats the run.
"""

import contextlib
import io
import json
import shutil
import sys
import tempfile

import numpy as np
import fmpy
from fmpy import read_model_description, extract
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

WHEELS = ("fl", "fr", "rl", "rr")
INPUTS = ["steering_wheel_angle_rad", "steer_addition_rad"] + [
    f"{kind}_command_{w}_nm" for kind in ("drive", "brake") for w in WHEELS
]
COMPARED = ["x_m", "y_m", "yaw_rate_radps"] + [f"wheel_speed_{w}_radps" for w in WHEELS]
PLANT_STEP_S = 0.001


def read_trace(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return data


def replay(fmu, trace, every):
    """Simulate the FMU at a communication step of `every` plant steps; the largest
    difference from the trace at the communication points."""
    n = len(trace)
    k = np.arange(0, n, every)
    signals = np.zeros(len(k), dtype=[("time", float)] + [(name, float) for name in INPUTS])
    # The communication points as FMPy computes them (start + i * interval), so the input
    # table is read at its own samples.
    signals["time"] = k * PLANT_STEP_S
    for name in INPUTS:
        signals[name] = trace[name][k]
    first = trace[0]
    stop = (k[-1]) * PLANT_STEP_S
    result = fmpy.simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=stop,
        step_size=every * PLANT_STEP_S,
        output_interval=every * PLANT_STEP_S,
        input=signals,
        start_values={
            "initial_speed_mps": float(first["vx_mps"]),
            "initial_x_m": float(first["x_m"]),
            "initial_y_m": float(first["y_m"]),
            "initial_yaw_rad": float(first["yaw_rad"]),
        },
        output=COMPARED,
    )
    assert len(result) == len(k), (len(result), len(k))
    return {name: float(np.max(np.abs(result[name] - trace[name][k]))) for name in COMPARED}


def bad_calls(fmu_path, version):
    """What bad parameter values, inputs and step sizes return and log."""
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(fmu_path)
    out = {}
    log = io.StringIO()
    try:
        with contextlib.redirect_stdout(log):
            if version == 2:
                fmu = fmpy.fmi2.FMU2Slave(
                    guid=md.guid,
                    unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="bad_calls",
                )
                set_real, get_real = fmu.setReal, fmu.getReal
            else:
                fmu = fmpy.fmi3.FMU3Slave(
                    guid=md.guid,
                    unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="bad_calls",
                )
                set_real, get_real = fmu.setFloat64, fmu.getFloat64
            fmu.instantiate()

            def status_of(call):
                try:
                    call()
                    return 0
                except FMICallException as e:
                    return int(e.status)

            if version == 2:
                fmu.setupExperiment(startTime=0.0)
            out["mu_left=-1"] = status_of(lambda: set_real([vr["mu_left"]], [-1.0]))
            out["initial_speed_mps=nan"] = status_of(
                lambda: set_real([vr["initial_speed_mps"]], [float("nan")])
            )
            out["set output x_m"] = status_of(lambda: set_real([vr["x_m"]], [1.0]))
            set_real([vr["initial_speed_mps"]], [20.0])
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            out["mu_left after initialization"] = status_of(
                lambda: set_real([vr["mu_left"]], [0.5])
            )
            out["brake_command_fl_nm=-5"] = status_of(
                lambda: set_real([vr["brake_command_fl_nm"]], [-5.0])
            )
            out["steering_wheel_angle_rad=inf"] = status_of(
                lambda: set_real([vr["steering_wheel_angle_rad"]], [float("inf")])
            )
            out["step 1.5 ms"] = status_of(
                lambda: fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.0015)
            )
            out["step from 3 s at 0 s"] = status_of(
                lambda: fmu.doStep(currentCommunicationPoint=3.0, communicationStepSize=0.001)
            )
            # The instance still works after its refusals.
            set_real([vr["steering_wheel_angle_rad"]], [0.5])
            fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
            out["speed after 0.5 s"] = get_real([vr["speed_mps"]])[0]
            out["state"] = state_roundtrip(fmu, version, vr, set_real, get_real)
            fmu.terminate()
            fmu.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    out["log"] = log.getvalue()
    return out


def state_roundtrip(fmu, version, vr, set_real, get_real):
    """Save the state at 0.5 s, run 0.5 s with braking, restore (in memory, then from its
    serialized bytes) and run again: the same outputs bit for bit?"""
    watched = [vr[name] for name in COMPARED]
    if version == 2:
        get, put, free = fmu.getFMUstate, fmu.setFMUstate, fmu.freeFMUstate
        ser, des = fmu.serializeFMUstate, fmu.deSerializeFMUstate
    else:
        get, put, free = fmu.getFMUState, fmu.setFMUState, fmu.freeFMUState
        ser, des = fmu.serializeFMUState, fmu.deserializeFMUState
    saved = get()
    blob = ser(saved)

    def run():
        set_real([vr["brake_command_fl_nm"], vr["brake_command_rr_nm"]], [800.0, 400.0])
        fmu.doStep(currentCommunicationPoint=0.5, communicationStepSize=0.5)
        return list(get_real(watched))

    first = run()
    put(saved)
    again = run()
    restored = des(blob)
    put(restored)
    third = run()
    free(saved)
    free(restored)
    return {"bytes": len(blob), "same in memory": first == again, "same serialized": first == third}


def main():
    fmu_path, trace_path = sys.argv[1], sys.argv[2]
    md = read_model_description(fmu_path)
    version = int(md.fmiVersion[0])
    trace = read_trace(trace_path)
    report = {
        "fmi_version": md.fmiVersion,
        "problems": validate_fmu(fmu_path),
        "replay": {"1 ms": replay(fmu_path, trace, 1), "10 ms": replay(fmu_path, trace, 10)},
        "errors": bad_calls(fmu_path, version),
    }
    print(json.dumps(report))


if __name__ == "__main__":
    main()
