"""The nonlinear handling model in the time domain, for verifying the condensed
steady-state handling quantities: constant forward speed U, lateral velocity v_y, yaw
rate r, roll φ (positive left side up, ISO 8855) and roll rate p, four wheels with
Magic Formula lateral tyres and relaxation, the car's position X, Y and heading ψ.

Equations (:mod:`.equations`, CasADi SX, written once; SI units; wheels i at
x_i = a (front) or −b (rear), y_i = ±t/2 (+ left)):

- steer:  δ_i = δ_rack,i(δ_sw) (front: each wheel's own angle over the steering-wheel
  angle, the rack and linkage; the right wheel the mirror of the left, so Ackermann)
  + δ_kin,i(z_i) (the corner's road-wheel angle over its own travel) + δ_c,i(F_y,i)
  (the compliance under the wheel's own lateral force and aligning moment), each a
  lookup of the left corner (mirrored: s·f(s·x), s = +1 left, −1 right) or a line;
- roll statics per axle (:class:`suspopt.dynamics.roll.AxleRoll`, the closed form
  :func:`~suspopt.dynamics.roll.roll_with_tyres` checks against the roll ramp on the
  kinematics): the wheels c·M = K′_s·φ_s + G·(a_y + g·φ), the tyres in series
  M = K_t·(φ − φ_s); φ_s the suspension's roll, φ the body's to the ground, M the
  overturning moment at the axle's contact patches, c the contact's rise per travel,
  K′_s the suspension's roll stiffness less the static loads on the contact's
  curvature, G the mass moment the linkage passes to the contacts (the sprung axle load
  through the roll centre, the wheels about their instant centres);
- travel:  z_i = −s·φ_s,axle·t/2;
- slip:  α_ss,i = δ_i − atan2(v_y + r·x_i, U − r·y_i);  relaxation
  α_i' = (U/σ_axle)·(α_ss,i − α_i);
- tyre (:mod:`suspopt.dynamics.tyre_lateral`, the quasi-static ramp steer's law too):
  F_y,i = D·sin(C·atan(B·α_e)), D = μ·F_z,i, B·C·D = C_α(F_z,i) =
  C_α0·(F_z/F_z0)·(1 − λ·(F_z − F_z0)), camber as the equivalent slip
  α_e = α_i + C_γ·γ_i/C_α, γ_i = s·camber(z_i) − φ + γ_c,i(F_y,i) the wheel's
  inclination towards +y (the corner's camber over travel, the body's roll, the
  compliance); aligning moment −t_p·F_y,i;
- loads:  F_z,i = W_axle/2 ∓ (M_axle + C_φ,axle·p)/t (− left, + right). The forces
  depend on the loads (and the suspension's roll, the camber compliance) and those on
  a_y = ΣF_y/m: the loop is closed by :data:`.equations.LOAD_PASSES` fixed-point
  passes from a_y = 0 (it contracts by about h·λ·|F_y|/(t·F_z) per pass, a few per
  cent; with λ = 0, rigid tyres and below the friction limit the forces do not depend
  on the loads and the first pass is exact);
- body (the sprung CG e = h_s − h_ra above the roll axis, h_ra the roll centres'
  height at the CG; I_x the sprung mass's roll inertia about its CG; I_xz neglected):
      m·(v_y' + U·r) − m_s·e·p' = Σ F_y,i·cos δ_i
      I_z·r' = Σ [x_i·F_y,i·cos δ_i + y_i·F_y,i·sin δ_i − t_p·F_y,i]
      (I_x + m_s·e²)·p' = R(v_y' + U·r) − ΣC_φ·p,
  R(a_y) = m·h·(a_y + g·φ) − g·ΣG·φ_s − ΣM the vehicle's moment about the road's centre
  line that the contact patches do not hold (zero in a steady state: the statics above;
  with rigid tyres, no unsprung mass and upright wheels R = m_s·e·a_y + m_s·g·e·φ −
  ΣK_s·φ − g·m_s·h_ra·φ, the textbook roll equation plus the static loads' moment
  about the roll centres)
  and X' = U·cos ψ − v_y·sin ψ, Y' = U·sin ψ + v_y·cos ψ, ψ' = r. The forward speed
  is held (the tyres' drag components are taken by the speed controller).

Integration (:mod:`.simulate`): fixed-step RK4 (1 ms), repeated with ``mapaccum`` and
compiled to C (:func:`suspopt.kinematics.compiled.compiled`), 1000 steps per call; the
steering either open loop (a steering-wheel trace, linear within a step) or from the
single-point preview driver (:func:`.simulate.driver_steer`) on a path of S-curves.
Events (:mod:`.events`): ISO 7401 step steer, a ramp steer fitted in its linear range,
the ISO 3888-2 double lane change with cone hits by the body's plan rectangle.
The vehicle: :class:`.params.HandlingVehicle` (:mod:`.params`).
"""
