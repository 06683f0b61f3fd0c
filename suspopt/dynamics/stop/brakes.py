"""The stop's brakes: calliper hardware (torque per pressure or a torque table, the rear
delivery ratio, the fluid lag), the driver's pressure command, and the pressure or
ratio for a deceleration and a force split."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...axles import AxleName
from ..brake_balance import G
from ..brake_sizing import rear_pressure_ratio, wheel_torque_for_decel
from ..vehicle import Vehicle

TABLE_POINTS = 12       # rows of a brake torque table


@dataclass(frozen=True)
class BrakeHardware:
    """Torque per line pressure per wheel (N·m/Pa), the rear delivery/line pressure
    ratio (a proportioning valve; 1 = none) and the fluid lag (s). Or, instead of the
    coefficients, a torque table (seed 000's CarSim "torque as nonlinear function of
    pressure"): (pressures Pa, front torques N·m, rear torques N·m) per wheel, pressures
    rising, at most ``TABLE_POINTS`` rows, linear between and beyond the rows."""

    torque_per_pa_front: float = 650e-6       # seed 000 CarSim: 650 N·m/MPa
    torque_per_pa_rear: float = 320e-6        # 320 N·m/MPa
    rear_ratio: float = 1.0
    time_constant: float = 0.06               # seed 000 CarSim: 0.06 s
    torque_table: tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]] | None = None

    def table(self) -> np.ndarray:
        """(3, TABLE_POINTS): pressures and the two torques, the coefficients as a
        straight line when no table is given; short tables padded along their last
        segment (the same piecewise-linear function)."""
        if self.torque_table is None:
            p = np.array([0.0, 1e6])
            rows = np.vstack([p, self.torque_per_pa_front * p, self.torque_per_pa_rear * p])
        else:
            rows = np.array(self.torque_table, float)
            if rows.ndim != 2 or rows.shape[0] != 3 or not 2 <= rows.shape[1] <= TABLE_POINTS:
                raise ValueError(f"a torque table has 3 rows of 2 to {TABLE_POINTS} values")
            if np.any(np.diff(rows[0]) <= 0):
                raise ValueError("the torque table's pressures must rise")
        n = rows.shape[1]
        if n < TABLE_POINTS:
            step = rows[:, -1] - rows[:, -2]
            extra = rows[:, -1:] + step[:, None] * np.arange(1, TABLE_POINTS - n + 1)
            rows = np.hstack([rows, extra])
        return rows

    def torque(self, pressure, axle: str):
        """Torque per wheel (N·m) at a calliper pressure (Pa), numbers."""
        rows = self.table()
        p = np.asarray(pressure, float)
        t = rows[1 if axle == AxleName.FRONT else 2]
        return _pw_lin(p, rows[0], t)

    def pressure(self, torque, axle: str):
        """The calliper pressure (Pa) that gives ``torque`` (torques rising with p)."""
        rows = self.table()
        t = rows[1 if axle == AxleName.FRONT else 2]
        if np.any(np.diff(t) <= 0):
            raise ValueError("the torque table's torques must rise with the pressure")
        return _pw_lin(np.asarray(torque, float), t, rows[0])


def _pw_lin(x, xs, ys):
    """Piecewise linear through (xs, ys), extended linearly beyond both ends."""
    k = np.clip(np.searchsorted(xs, x) - 1, 0, len(xs) - 2)
    return ys[k] + (ys[k + 1] - ys[k]) * (x - xs[k]) / (xs[k + 1] - xs[k])


@dataclass(frozen=True)
class BrakeCommand:
    """Master-cylinder pressure command: 0 for ``reaction_time``, a linear build-up to
    ``pressure`` (Pa) over ``build_up_time``, held for ``hold_time``, then rising at
    ``rate`` (Pa/s; 0 = a plain stop). ABS thresholds are slips."""

    pressure: float
    reaction_time: float = 0.0
    build_up_time: float = 0.2
    hold_time: float = 0.0
    rate: float = 0.0
    abs: bool = False
    abs_slip_high: float = 0.25
    abs_slip_low: float = 0.14
    abs_dump_time: float = 0.03


def rear_ratio_for_share(share, vehicle: Vehicle, brakes: BrakeHardware):
    """Rear delivery ratio that makes the front share of the *tyre* braking force β in a
    steady stop: per wheel T = R·(F_axle/2) + I_w·a/R, so T1/T2 = (β·m + 2·I_w/R²) /
    ((1-β)·m + 2·I_w/R²) at any deceleration. Linear brakes only: a torque table sets
    the split itself."""
    if brakes.torque_table is not None:
        raise ValueError("a torque table sets the brake split itself")
    return float(rear_pressure_ratio(share, vehicle.mass_kg, vehicle.wheel_radius_m,
                                     vehicle.wheel_inertia_kg_m2, brakes.torque_per_pa_front,
                                     brakes.torque_per_pa_rear))


def line_pressure_for_decel(decel_g, share, vehicle: Vehicle, brakes: BrakeHardware):
    """Front line pressure (Pa) for a steady deceleration (g) by the tyres' braking
    force alone (no grade, no drag) with front force share β:
    T1 = R·β·m·j·g/2 + I_w·j·g/R per wheel."""
    return float(brakes.pressure(wheel_torque_for_decel(
        decel_g * G, share, vehicle.mass_kg, vehicle.wheel_radius_m,
        vehicle.wheel_inertia_kg_m2), AxleName.FRONT))


def with_share(vehicle: Vehicle, brakes: BrakeHardware, share: float) -> BrakeHardware:
    """The hardware with the rear delivery ratio that realises front force share β."""
    return replace(brakes, rear_ratio=rear_ratio_for_share(share, vehicle, brakes))
