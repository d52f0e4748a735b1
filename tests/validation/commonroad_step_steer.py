"""Ramp/step steer of CommonRoad MB model (BMW 320i, vehicle id 2) at 80 km/h.

Usage: step_steer.py [T_ramp_s] [--raw-init]
  T_ramp_s   : duration of the linear ramp 0 -> 0.05 rad road-wheel angle (default 2.0 s)
  --raw-init : use init_mb() as is (NOT a vertical equilibrium, see commonroad_mb.md section 2)

The MB model's input is u = [steering-angle velocity (rad/s), longitudinal acceleration (m/s^2)],
so the ramp is realised as a constant steer rate 0.05/T_ramp during [0, T_ramp], then 0.
All outputs are in the model's own (SAE-like: x fwd, y right, z down) axes.
"""
import sys, time, math
import numpy as np
from scipy.integrate import solve_ivp, odeint
from vehiclemodels.parameters_vehicle2 import parameters_vehicle2
from vehiclemodels.init_mb import init_mb
from vehiclemodels.vehicle_dynamics_mb import vehicle_dynamics_mb

args = [a for a in sys.argv[1:] if not a.startswith('--')]
T_RAMP = float(args[0]) if args else 2.0
RAW = '--raw-init' in sys.argv
DELTA_END, V0, T_END = 0.05, 80 / 3.6, 3.0
p = parameters_vehicle2()

def x0_equilibrium(p, v):
    """init_mb + sprung heave/pitch chosen so all suspension deflections z_S = 0 (the
    static preload m_s*g*b/(2(a+b)) in F_S then balances gravity exactly)."""
    x = init_mb([0, 0, 0, v, 0, 0, 0], p)     # [sx, sy, delta, v, psi, psi_dot, beta]
    if not RAW:
        theta = (x[21] - x[16]) / (p.a + p.b)  # pitch so z_SLF = z_SLR = 0
        x[8] = theta
        x[11] = x[16] + p.a * theta            # sprung z (positive down)
    return x

def steer_rate(t):
    return DELTA_END / T_RAMP if t < T_RAMP else 0.0

def rhs(t, x):
    return vehicle_dynamics_mb(list(x), [steer_rate(t), 0.0], p)

def outputs(x, t):
    f = vehicle_dynamics_mb(list(x), [steer_rate(t), 0.0], p)
    r, u, v = x[5], x[3], x[10]
    ay = f[10] + r * u                       # sprung-mass lateral accel (body y)
    return dict(t=t, delta=x[2], u=u, r=r, ay=ay, beta=math.atan2(v, u), roll=x[6])

x0 = x0_equilibrium(p, V0)
t_pts = [0.5, 1.0, 2.0, 3.0]

# --- solve_ivp (LSODA), integrated piecewise so the steer-rate discontinuity is a segment boundary
tic = time.perf_counter()
segs = sorted(set([0.0, min(T_RAMP, T_END), T_END]))
xs, ts, xcur = [], [], np.array(x0, float)
for ta, tb in zip(segs[:-1], segs[1:]):
    te = [t for t in t_pts if ta < t < tb] + [tb]          # always end exactly at tb
    sol = solve_ivp(rhs, (ta, tb), xcur, method='LSODA', t_eval=te, rtol=1e-8, atol=1e-10)
    assert sol.success, sol.message
    for t, x in zip(sol.t, sol.y.T):
        if any(abs(t - tp) < 1e-12 for tp in t_pts):
            ts.append(t); xs.append(x)
    xcur = sol.y[:, -1]
toc = time.perf_counter() - tic

print(f"T_ramp = {T_RAMP} s, init = {'raw init_mb' if RAW else 'equilibrium'}; solve_ivp LSODA wall time {toc:.3f} s for {T_END} s")
print(" t[s]  delta[rad]  u[m/s]  yawrate[rad/s]  ay[m/s^2]  beta[rad]  roll[rad]")
for t, x in zip(ts, xs):
    o = outputs(x, t)
    print(f"{o['t']:4.1f}  {o['delta']:9.5f}  {o['u']:7.3f}  {o['r']:13.6f}  {o['ay']:9.5f}  {o['beta']:9.6f}  {o['roll']:9.6f}")

# --- same with odeint (as in the package README), fixed output grid
def rhs_odeint(x, t):
    return vehicle_dynamics_mb(list(x), [steer_rate(t), 0.0], p)
tic = time.perf_counter()
tgrid = np.arange(0.0, T_END + 1e-9, 0.01)
X = odeint(rhs_odeint, x0, tgrid, rtol=1e-8, atol=1e-10, tcrit=[T_RAMP] if T_RAMP < T_END else None)
toc2 = time.perf_counter() - tic
print(f"odeint (LSODA, 0.01 s output grid, tcrit at ramp end) wall time {toc2:.3f} s")
for t in t_pts:
    i = int(round(t / 0.01)); o = outputs(X[i], t)
    print(f"{o['t']:4.1f}  {o['delta']:9.5f}  {o['u']:7.3f}  {o['r']:13.6f}  {o['ay']:9.5f}  {o['beta']:9.6f}  {o['roll']:9.6f}")
