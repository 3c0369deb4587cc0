"""The train layout: cars, their vehicle blocks, wheel positions and the train's window.

A train is ``train.cars`` cars whose centres are ``train.car_length`` apart; car 1 leads with
its centre at x = 0 at t = 0, car c (0-based) has its centre at ``-c * car_length``. Each car
is the 10-DOF half vehicle of :mod:`hsrdyna.physics.vehicle` (its own matrices when
``train.vehicles`` gives per-car data). The cars are not coupled vertically: the vehicle
operators are block diagonal, one 10 x 10 block per car, and the cars interact only through
the track. Wheels are numbered from the front: car c owns wheels ``4 c .. 4 c + 3`` (0-based).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hsrdyna.config.loader import Config
from hsrdyna.physics.vehicle import N_DOF, WHEEL_DOFS, HalfVehicle, half_vehicle

__all__ = ["Train", "train_layout", "BODY_DOF", "BOGIE_DOFS"]

#: the car body's bounce DOF and the two bogies' bounce DOFs inside a car's block
BODY_DOF = 0
BOGIE_DOFS = np.array([2, 4])


@dataclass(frozen=True)
class Train:
    """Layout and operators of a train of uncoupled cars.

    Attributes
    ----------
    cars : tuple of HalfVehicle
        The cars, front to back.
    car_length : float
        Distance between neighbouring car centres [m].
    centres : ndarray (n_cars,)
        Car-centre positions relative to car 1's centre [m] (0, -L, -2L, ...).
    wheel_offsets : ndarray (4 n_cars,)
        Wheel positions relative to car 1's centre [m], leading wheel first.
    wheel_car : ndarray of int (4 n_cars,)
        The car (0-based) of each wheel.
    wheel_dof : ndarray of int (4 n_cars,)
        Each wheel's DOF inside its car's block (6..9).
    window_length : float
        Length of the computational window of the whole train (mode window) [m].
    window_centre : float
        Centre of that window relative to car 1's centre [m] (the train's middle).
    """

    cars: tuple[HalfVehicle, ...]
    car_length: float
    centres: np.ndarray
    wheel_offsets: np.ndarray
    wheel_car: np.ndarray
    wheel_dof: np.ndarray
    window_length: float
    window_centre: float

    @property
    def n_cars(self) -> int:
        """Number of cars."""
        return len(self.cars)

    @property
    def n_wheels(self) -> int:
        """Number of wheels (4 per car)."""
        return self.wheel_offsets.size

    @property
    def n_dof(self) -> int:
        """Vehicle DOFs of the whole train (10 per car)."""
        return N_DOF * self.n_cars

    @property
    def global_wheel_dofs(self) -> np.ndarray:
        """Index of each wheel's DOF in the train's vehicle vector (car c at 10 c ...)."""
        return self.wheel_car * N_DOF + self.wheel_dof

    @property
    def static_wheel_load(self) -> np.ndarray:
        """Static load P0 of each wheel [N] (its car's P0)."""
        return np.array([self.cars[c].static_wheel_load for c in self.wheel_car])

    @property
    def gravity_load(self) -> np.ndarray:
        """Gravity load of the train's vehicle DOFs [N] (one car: that car's array)."""
        if self.n_cars == 1:
            return self.cars[0].gravity_load
        return np.concatenate([c.gravity_load for c in self.cars])

    def block_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Block-diagonal M, C, K of the train's vehicle DOFs (one car: that car's arrays)."""
        if self.n_cars == 1:
            c = self.cars[0]
            return c.M, c.C, c.K
        out = []
        for name in ("M", "C", "K"):
            A = np.zeros((self.n_dof, self.n_dof))
            for i, car in enumerate(self.cars):
                A[i * N_DOF : (i + 1) * N_DOF, i * N_DOF : (i + 1) * N_DOF] = getattr(car, name)
            out.append(A)
        return out[0], out[1], out[2]


def train_layout(cfg: Config, vehicle: HalfVehicle | None = None) -> Train:
    """The train of a configuration.

    Parameters
    ----------
    cfg : Config
    vehicle : HalfVehicle, optional
        The ``vehicle`` section's half vehicle, when already built (used for every car when
        ``train.vehicles`` is empty).
    """
    t = cfg.train
    n = int(t.cars)
    g = cfg.scenario.gravity
    if t.vehicles:
        cars = tuple(half_vehicle(v, g) for v in t.vehicles)
    else:
        hv = half_vehicle(cfg.vehicle, g) if vehicle is None else vehicle
        cars = (hv,) * n
    L = float(t.car_length)
    if n == 1:
        centres = np.zeros(1)
        offsets = cars[0].wheel_offsets
    else:
        centres = -L * np.arange(n, dtype=float)
        offsets = np.concatenate(
            [c + car.wheel_offsets for c, car in zip(centres, cars, strict=True)]
        )
    wheel_car = np.repeat(np.arange(n, dtype=np.int64), WHEEL_DOFS.size)
    wheel_dof = np.tile(WHEEL_DOFS.astype(np.int64), n)
    if t.window_length is None:
        window = cfg.track.mesh.window_length + (n - 1) * L
    else:
        window = float(t.window_length)
    return Train(
        cars=cars,
        car_length=L,
        centres=centres,
        wheel_offsets=offsets,
        wheel_car=wheel_car,
        wheel_dof=wheel_dof,
        window_length=window,
        window_centre=-(n - 1) * L / 2,
    )
