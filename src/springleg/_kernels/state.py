"""Named layouts of the state vectors, shared by the kernels and the models.

Only ``enum.IntEnum`` classes live here (no numba import): numba reads an ``IntEnum`` member
as an integer constant, so a kernel indexes ``z[ConservativeStance.Y]`` at no cost, and the
Python model of the same family indexes the same names.  ``N_STANCE`` in ``layout`` is the
length of every stance vector.
"""

from __future__ import annotations

from enum import IntEnum


class Flight(IntEnum):
    """Flight state (eq. 1), and the body part of every phase: m, m/s, x forward, y up."""

    X = 0
    Y = 1
    VX = 2
    VY = 3


class ConservativeStance(IntEnum):
    """Stance of the conservative SLIP (eq. 2), in the frame of the (sliding) foot."""

    DX = 0  # x - x_foot, m
    Y = 1  # hip height, m
    U = 2  # vx - roll_speed, m/s
    VY = 3  # m/s
    SPRING_WORK = 4  # work of the spring force on the body, foot frame, J
    SLIDE_WORK = 5  # work of the leg force through the sliding foot, J


class ClockStance(IntEnum):
    """Stance of the clock-driven SLIP (eq. 4), polar about the foot; phi is the clock's."""

    R = 0  # leg length, m
    RDOT = 1  # m/s
    MOTOR_WORK = 2  # J
    DAMPER_LOSS = 3  # J, >= 0
    SPRING_WORK = 4  # J
    SLIDE_WORK = 5  # J


class ElasticaStance(IntEnum):
    """Stance of the elastica C-leg in rolling contact (clock-driven): body position relative
    to the contact origin and velocity, with the work quadratures."""

    X = 0  # X - O, m
    Y = 1  # m
    VX = 2  # m/s
    VY = 3  # m/s
    MOTOR_WORK = 4  # J
    DAMPER_LOSS = 5  # J
