"""Reference traces of CommonRoad's multi-body model (the peer) on the BMW 320i at 80 km/h.

Writes tests/validation/commonroad/<maneuver>_<variant>.csv, which the Rust test
tests/tests/commonroad_mb.rs compares with the plant's bmw_320i preset. Needs the peer:

    python -m venv /tmp/cr && /tmp/cr/bin/pip install commonroad-vehicle-models==3.0.2
    /tmp/cr/bin/python tests/validation/commonroad_reference.py

Variants, each the one before with one structural difference of the peer taken out (the
evidence for each is in tests/validation/commonroad_mb.md, section 9):
- `shipped`: `vehicle_dynamics_mb` with `parameters_vehicle2()` exactly as installed;
- `iso`: its camber passed to its lateral tire formulas with the ISO sign (the tire data
  are ISO/TYDEX: at zero slip F_y = -1.02 F_z gamma, but the model's y axis points right, so
  as shipped a wheel leaning right is pushed left), and the offsets p_hx1, p_vx1, p_hy1,
  p_vy1 zero (the model multiplies p_hy1 and p_vy1 by sgn(gamma): in roll both wheels of an
  axle push the same way, and the force jumps as the camber crosses zero);
- `axis`: its slip angles taken with the lateral velocity of the roll axis (on the ground)
  below the sprung CG, x[10] - h_s x[7], instead of the sprung CG's, which sways with roll,
  corrected by the unsprung roll rate times the wheel radius (which moves the wheel centre
  of a wheel rolling on its tire about the ground, not its contact patch);
- `yaw`: its yaw equation about the whole car's CG (it sums the tire forces' moments about
  the sprung CG with the whole car's inertia, leaving out the unsprung masses' inertia
  forces, whose moment about the sprung CG is m d a_y);
- `lever`: its tire lateral compliance K_lt zero (it moves each tire's vertical force
  K_lt F_y sideways, an overturning moment on the unsprung mass that rolls it further on
  its tires; the plant has no such moment).

Each maneuver is a road-wheel angle delta(t) (ISO 8855: positive left) given to the peer as
its steering-rate input, integrated with classic RK4 at 0.25 ms (the rate is piecewise
smooth, its kinks on step boundaries), starting from the vertical equilibrium (the peer's
init_mb is not one: commonroad_mb.md, section 2). Columns, ISO 8855 axes and SI units,
every 10 ms:
  t_s, road_wheel_angle_rad, speed_mps (body x velocity), yaw_rate_radps,
  ay_mps2 (the whole car's CG: the masses' accelerations weighted),
  sideslip_rad (atan(v / u) of the point on the roll axis, at the ground, below the whole
  car's CG: the sprung mass's sway taken out),
  roll_rad (the sprung mass's roll, positive with the left side up).
"""
import importlib.metadata
import inspect
import math
import os
import sys
import time

import numpy as np
import vehiclemodels.utils.tire_model as tire_model
import vehiclemodels.vehicle_dynamics_mb as mb_module
from vehiclemodels.init_mb import init_mb
from vehiclemodels.parameters_vehicle2 import parameters_vehicle2

V0 = 80.0 / 3.6
STEP = 0.25e-3
SAMPLE = 0.01
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "commonroad")

_lateral = tire_model.formula_lateral
_lateral_comb = tire_model.formula_lateral_comb


def iso_camber(on):
    """Pass the model's camber to its lateral tire formulas with the ISO sign (or as shipped)."""
    if on:
        tire_model.formula_lateral = lambda a, g, fz, p: _lateral(a, -g, fz, p)
        tire_model.formula_lateral_comb = lambda k, a, g, mu, fz, f0, p: _lateral_comb(
            k, a, -g, mu, fz, f0, p
        )
    else:
        tire_model.formula_lateral = _lateral
        tire_model.formula_lateral_comb = _lateral_comb


axis_source_holder = {}


def axis_slip_model():
    """The peer's function with its slip angles taken from the lateral velocity of the roll
    axis (on the ground) below the sprung CG, x[10] - h_s x[7], instead of the sprung CG's
    own, which sways with the roll, less the unsprung roll rate times the wheel radius (the
    unsprung masses roll on their tires about the ground, which moves the wheel centres,
    not the contact patches)."""
    src = inspect.getsource(mb_module.vehicle_dynamics_mb)
    front = "(x[10] + p.a*x[5] - x[14]*(p.R_w - x[16]))"
    rear = "(x[10] - p.b*x[5] - x[19]*(p.R_w - x[21]))"
    assert src.count(front) == 2 and src.count(rear) == 2, "the peer's slip lines changed"
    src = src.replace(front, "(x[10] - p.h_s*x[7] + p.a*x[5])")
    src = src.replace(rear, "(x[10] - p.h_s*x[7] - p.b*x[5])")
    src = src.replace("def vehicle_dynamics_mb(", "def vehicle_dynamics_mb_axis(")
    scope = dict(vars(mb_module))
    exec(compile(src, "vehicle_dynamics_mb (roll-axis slip)", "exec"), scope)
    axis_source_holder["source"] = src
    return scope["vehicle_dynamics_mb_axis"]


def yaw_balance_model():
    """`axis_slip_model`, and its yaw equation taken about the whole car's CG: the peer sums
    the tire forces' moments about the sprung CG (p.a, p.b) with the whole car's I_z, which
    leaves out the moment of the unsprung masses' inertia forces; the rigid-body correction
    adds m d a_y (d: the whole CG this far behind the sprung CG, a_y: the sprung CG's lateral
    acceleration, sumY_s / m_s) and the parallel-axis term m d^2."""
    if "source" not in axis_source_holder:
        axis_slip_model()
    src = axis_source_holder["source"]
    old = "f.append(1/(p.I_z - (p.I_xz_s)**2/p.I_Phi_s)*(sumN + p.I_xz_s/p.I_Phi_s*sumL))"
    assert src.count(old) == 1, "the peer's yaw equation changed"
    d = "((p.m_s*p.a + p.m_ur*(p.a + p.b))/p.m - p.a)"
    src = src.replace(old, f"f.append(1/(p.I_z + p.m*{d}**2 - (p.I_xz_s)**2/p.I_Phi_s)*(sumN "
                           f"+ p.m*{d}*sumY_s/p.m_s + p.I_xz_s/p.I_Phi_s*sumL))")
    src = src.replace("def vehicle_dynamics_mb_axis(", "def vehicle_dynamics_mb_yaw(")
    scope = dict(vars(mb_module))
    exec(compile(src, "vehicle_dynamics_mb (roll-axis slip, yaw about the CG)", "exec"), scope)
    return scope["vehicle_dynamics_mb_yaw"]


def params(variant):
    p = parameters_vehicle2()
    if variant != "shipped":
        for k in ("p_hx1", "p_vx1", "p_hy1", "p_vy1"):
            setattr(p.tire, k, 0.0)
    if variant == "lever":
        p.K_lt = 0.0
    return p


def equilibrium(p, v):
    """init_mb, with the sprung heave and pitch that put every suspension at its static
    position (z_S = 0), where the springs' preload balances gravity."""
    x = init_mb([0, 0, 0, v, 0, 0, 0], p)
    theta = (x[21] - x[16]) / (p.a + p.b)
    x[8] = theta
    x[11] = x[16] + p.a * theta
    return np.array(x, float)


# Road-wheel angle programmes (ISO: positive left), each (delta(t), rate(t), duration s,
# speed held?). Rates stay within the peer's 0.4 rad/s limit.
def step():
    t0, amp, rate = 0.5, 0.02, 0.4
    t1 = t0 + amp / rate

    def d(t):
        return 0.0 if t < t0 else (rate * (t - t0) if t < t1 else amp)

    def r(t):
        return rate if t0 <= t < t1 else 0.0

    return d, r, 4.0, False


def pulse():
    t0, amp, half = 0.5, 0.03, 0.15
    rate = amp / half

    def d(t):
        if t < t0 or t >= t0 + 2 * half:
            return 0.0
        return rate * (t - t0) if t < t0 + half else amp - rate * (t - t0 - half)

    def r(t):
        if t < t0 or t >= t0 + 2 * half:
            return 0.0
        return rate if t < t0 + half else -rate

    return d, r, 4.0, False


def sine_with_dwell():
    """FMVSS 126's shape at 0.7 Hz: three quarters of a sine, 0.5 s at its trough, the last
    quarter; amplitude 0.03 rad of road-wheel angle."""
    t0, amp, f, dwell = 0.5, 0.03, 0.7, 0.5
    w = 2 * math.pi * f
    t1 = t0 + 0.75 / f
    t2 = t1 + dwell
    t3 = t2 + 0.25 / f

    def d(t):
        if t < t0 or t >= t3:
            return 0.0
        if t < t1:
            return amp * math.sin(w * (t - t0))
        if t < t2:
            return -amp
        return amp * math.sin(w * (t - t0 - dwell))

    def r(t):
        if t < t0 or t >= t3 or t1 <= t < t2:
            return 0.0
        if t < t1:
            return amp * w * math.cos(w * (t - t0))
        return amp * w * math.cos(w * (t - t0 - dwell))

    return d, r, t3 + 2.0, False


def steer_ramp():
    """ISO 4138's constant-speed method: the road-wheel angle rises slowly (0.004 rad/s to
    0.04 rad) while the speed is held at 80 km/h; the car passes through its steady states
    up to 7 m/s^2."""
    t0, rate, t1 = 0.5, 0.004, 10.5

    def d(t):
        return 0.0 if t < t0 else rate * (min(t, t1) - t0)

    def r(t):
        return rate if t0 <= t < t1 else 0.0

    return d, r, 11.0, True


ALL_VARIANTS = ("shipped", "iso", "axis", "yaw", "lever")
VARIANTS = [a for a in sys.argv[1:] if a in ALL_VARIANTS] or list(ALL_VARIANTS)

MANEUVERS = dict(step_steer=step, pulse_steer=pulse, sine_with_dwell=sine_with_dwell,
                 steer_ramp=steer_ramp)

# Speed hold of the ramp: the same law drives the plant (tests/tests/commonroad_mb.rs).
SPEED_GAIN = 2.0


def run(model, p, maneuver):
    delta, rate, duration, hold = MANEUVERS[maneuver]()

    def u(t, x):
        # ISO delta positive left is the peer's negative (its y points right).
        accel = max(0.0, SPEED_GAIN * (V0 - x[3])) if hold else 0.0
        return [-rate(t), accel]

    def f(t, x):
        return np.array(model(list(x), u(t, x), p))

    x = equilibrium(p, V0)
    n = int(round(duration / STEP))
    every = int(round(SAMPLE / STEP))
    rows = []
    m = p.m
    # The whole car's CG lies this far behind the sprung CG, m.
    back = (p.m_s * p.a + p.m_ur * (p.a + p.b)) / m - p.a
    for k in range(n + 1):
        t = k * STEP
        if k % every == 0:
            d = f(t, x)
            r, uu = x[5], x[3]
            ay = (p.m_s * (d[10] + r * uu) + p.m_uf * (d[15] + r * uu)
                  + p.m_ur * (d[20] + r * uu)) / m
            # Roll axis on the ground: the sprung CG sways h_s phi' to the peer's +y.
            v_axis = x[10] - p.h_s * x[7] - back * r
            rows.append((t, -x[2], uu, -r, -ay, -math.atan2(v_axis, uu), x[6]))
        if k == n:
            break
        # The rate's kinks fall on step boundaries: the stages at the ends take it from
        # inside the step.
        h = STEP
        t_in, t_out = t + 1e-6 * h, t + (1.0 - 1e-6) * h
        k1 = f(t_in, x)
        k2 = f(t + h / 2, x + h / 2 * k1)
        k3 = f(t + h / 2, x + h / 2 * k2)
        k4 = f(t_out, x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    # The steer angle the peer integrated from the rate is the programme's (to 1e-5 rad: the
    # sine with dwell's kinks fall inside steps; the CSV carries the peer's own angle, which
    # the plant is given).
    assert abs(-x[2] - delta(n * STEP)) < 1e-5, (x[2], delta(n * STEP))
    return rows


def write(maneuver, variant, rows, wall_s):
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, f"{maneuver}_{variant}.csv")
    with open(path, "w") as fh:
        fh.write(f"# CommonRoad vehicle_dynamics_mb (commonroad-vehicle-models "
                 f"{importlib.metadata.version('commonroad-vehicle-models')}), "
                 f"BMW 320i (parameters_vehicle2), variant '{variant}', {maneuver} at 80 km/h; "
                 f"RK4 at {STEP * 1e3} ms; tests/validation/commonroad_reference.py\n")
        fh.write("t_s,road_wheel_angle_rad,speed_mps,yaw_rate_radps,ay_mps2,sideslip_rad,roll_rad\n")
        for row in rows:
            fh.write(",".join(f"{v:.9g}" for v in row) + "\n")
    print(f"{path}: {len(rows)} rows, {wall_s:.1f} s", flush=True)


def main():
    which = [a for a in sys.argv[1:] if a in MANEUVERS] or list(MANEUVERS)
    models = dict(axis=axis_slip_model(), yaw=yaw_balance_model(), lever=yaw_balance_model())
    variants = [v for v in ALL_VARIANTS if v in VARIANTS]
    for variant in variants:
        iso_camber(variant != "shipped")
        model = models.get(variant, mb_module.vehicle_dynamics_mb)
        p = params(variant)
        for maneuver in which:
            tic = time.perf_counter()
            rows = run(model, p, maneuver)
            write(maneuver, variant, rows, time.perf_counter() - tic)
    iso_camber(False)


if __name__ == "__main__":
    main()
