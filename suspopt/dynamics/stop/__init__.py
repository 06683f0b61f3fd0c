"""Straight-line stop in the time domain: longitudinal, heave/pitch and wheel-spin
dynamics with load transfer, anti-dive/anti-lift, Magic Formula tyres, hydraulic brakes
with a first-order lag and an optional slip-threshold ABS.

Model (one wheel model per axle carrying both wheels, straight line, symmetric):

- vehicle: m·dv/dt = -(F_x1 + F_x2) - ½ρ·CxS·v² - f·m·g·cos α - m·g·sin α;
- body heave z (up) and pitch θ (nose down, ISO 8855) on the axle ride rates k_i and
  dampers c_i (whole vehicle mass, the unsprung masses' own vertical motion neglected):
  suspension compressions δ1 = -z + a·θ, δ2 = -z - b·θ; the braking forces reach the
  body through the linkage with vertical components F_x1·tan θ1 (anti-dive) and
  -F_x2·tan θ2 (anti-lift, rear), so U1 = k1·δ1 + c1·δ1' + F_x1·tan θ1,
  U2 = k2·δ2 + c2·δ2' - F_x2·tan θ2, m·z'' = U1 + U2 and
  I_y·θ'' = (F_x1 + F_x2)·h - a·U1 + b·U2; normal loads F_zi = static_i + U_i. In the
  steady state U1 = (F_x1 + F_x2)·h/L: the load transfer of the closed forms, whatever
  the anti-dive (which changes how the body pitches, not the loads); the static
  loads are the weight's normal component m·g·cos α·(b, a)/L, the slope's moment
  entering through the tyre forces that hold it;
- wheels: 2·I_w·dω/dt = F_x·R - 2·T_b, the brake's T_b = T while the wheel turns and,
  once it has stopped, whatever holds it (up to T: Karnopp's stick-slip friction, so a
  locked wheel stays at ω = 0 and the brake never drives it backwards); tyre force from
  the transient slip of the contact point's deflection u, relaxation length and carcass
  damping (:mod:`suspopt.dynamics.tyre_longitudinal`: no division by V, damped at standstill);
- brakes: the master-cylinder pressure command (reaction, linear build-up, hold, an
  optional further ramp) reaches the front callipers at ratio 1 and the rear at
  ``rear_ratio`` through first-order lags τ; torque per wheel T = K·p (Eq. 29 of seed
  001 or seed 000's CarSim coefficients 650/320 N·m/MPa) or from a torque table;
- ABS (optional, seed 000): per axle, reduce (dump, dp/dt = -p/τ_dump) above
  ``abs_slip_high``, hold between, increase (normal lag) below ``abs_slip_low``; off
  below ``ABS_MIN_SPEED``, where production ABS stops controlling (the wheels may then
  lock for the last metres). The slips are the wheels' (V - ω·R)/max(V, SLIP_FLOOR).

The right-hand side is written once (:func:`.equations.rhs_function`, CasADi SX) and integrated by a
fixed-step RK4 built as a CasADi Function and repeated with ``mapaccum``, so the whole
stop is one compiled call; the ABS modes are updated once per step from the slips at
its start, and a wheel whose rotation would reverse within a step is stopped. The stop
runs to rest: the step in which v crosses zero is cut to the length that ends at v = 0
(the event located to 1e-7 m/s), after which the vehicle and its wheels stay at rest.
No extrapolation: distance and time are the trace's last point.

The vehicle is the :class:`~suspopt.dynamics.vehicle.Vehicle` record (its axles' ride
rates, dampers and anti slopes); grade, air and rolling resistance the
:class:`.equations.StopConditions`. Modules: :mod:`.brakes` (hardware, command, the
pressure for a deceleration), :mod:`.equations` (the right-hand side),
:mod:`.simulate` (the integration to rest, the lock test).

SI units throughout (m, s, N, Pa, rad) unless a name says otherwise.
"""
