"""Will the motor turn it? Quasi-static forces, motor torque and bar loads over one revolution.

Over the motor angles of ``chacra simulate`` (one revolution from pose A, in
the direction chacra runs the motor) every part is held in equilibrium:

- gravity pulls every part, ``mass = area (holes removed) x thickness x density``,
  towards -y of the world, g = 9.81 m/s^2; with positions in mm the generalized
  forces are ``Q = -dV/dx`` in N and N*mm;
- the constraint forces are the Lagrange multipliers of the very constraints the
  solver uses (:class:`chacra.kinematics.ConstraintSystem`): ``J^T lambda = -Q``.
  The multiplier of a pin's two rows is the force (N) the pin exerts on its
  ``body_a`` (the opposite on ``body_b``), that of the motor row the motor's
  torque (N*mm) in its turning direction;
- pin friction is Coulomb friction: at every pin a torque ``mu |F| r`` (r the pin's
  radius) opposing the pins' relative rotation, whose rate comes from the motion
  (``J v = e_motor``). Friction changes the joint forces it comes from, so the
  equilibrium is solved again with the friction torques as loads, a few times
  (each pass changes the forces by about ``mu r / arm``, a few per cent).

The torque against gravity alone equals the rate of the potential energy,
``dV/dmotor = -Q . v``: the tests check it against finite differences of the
potential energy along the simulated motion, and against MuJoCo.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field

import numpy as np

from chacra.analysis.bars import BarLoad, bar_loads
from chacra.analysis.mass import MassProperties, PartShape, mass_properties, pin_points
from chacra.analysis.play import PlayResult, part_vertices, play
from chacra.analysis.triangular import BatchedJacobian
from chacra.errors import KinematicsError
from chacra.hardware import DEFAULT_HARDWARE
from chacra.kinematics import Kinematics, lock_error, motor_angles
from chacra.model import Mechanism

__all__ = [
    "RANGE_LOST_NOTICEABLE_DEG",
    "GRAVITY",
    "shapes_of",
    "Analysis",
    "AnalysisSettings",
    "BarLoad",
    "FrictionLockError",
    "MassProperties",
    "PartLoad",
    "PartShape",
    "analyze_mechanism",
    "default_shapes",
    "jacobians",
    "mass_properties",
    "pin_points",
]

GRAVITY = 9.81  # m/s^2
_FRICTION_PASSES = 3  # equilibrium solved again with the friction of the previous pass
_LOCK_GROWTH = 1e4  # pin forces this many times those against gravity alone: friction locks it

@dataclass(frozen=True)
class AnalysisSettings:
    """Material, pins and steps of an analysis.

    Attributes
    ----------
    thickness : float
        Plate thickness, mm.
    density : float
        Of the plate, g/cm^3 (birch plywood about 0.68).
    friction : float
        Coulomb coefficient between pin and hole.
    pin, hole : float
        Diameters, mm; the radial clearance is ``(hole - pin) / 2``.
    modulus : float
        Young's modulus of the plate, N/mm^2 (MPa): plywood about 8000.
    bar_width : float
        Width of a bar that has no outline, mm (the fabrication's slot width).
    steps : int
        Motor steps over the revolution.
    """

    thickness: float = DEFAULT_HARDWARE.thickness
    density: float = 0.68
    friction: float = 0.3
    pin: float = DEFAULT_HARDWARE.pin
    hole: float = DEFAULT_HARDWARE.hole
    modulus: float = 8000.0
    bar_width: float = 8.0
    steps: int = 360

    def __post_init__(self) -> None:
        for name in ("thickness", "density", "pin", "hole", "modulus", "bar_width"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a positive number, got {value!r}")
        if not (isinstance(self.friction, (int, float)) and math.isfinite(self.friction) and self.friction >= 0):
            raise ValueError(f"friction: must be a number of at least 0, got {self.friction!r}")
        if self.hole <= self.pin:
            raise ValueError(f"hole: must be larger than the pin ({self.pin:g} mm), got {self.hole:g}")
        if isinstance(self.steps, bool) or not isinstance(self.steps, numbers.Integral) or self.steps < 1:
            raise ValueError(f"steps: must be a whole number of at least 1, got {self.steps!r}")

    @property
    def clearance(self) -> float:
        """Radial clearance of a pin in its hole, mm."""
        return (self.hole - self.pin) / 2


@dataclass(frozen=True)
class PartLoad:
    """A part's weight and play.

    Attributes
    ----------
    body, role : str
    mass_g : float
    play_mm : float
        Largest distance any point of the part can move from its simulated pose
        through the clearance of the pins (motor held), at the worst moment (of
        the steps evaluated: see :func:`chacra.analysis.play.play`).
    play_motor_deg : float
    angular_play_deg : float
        Largest rotation the clearances allow it, at the worst moment.
    play_at_pose_b_mm : float or None
        The play at the step closest to pose B.
    range_lost_deg : float or None
        Rotation the part may fall short of pose B by: its angular play there.
    turn_deg : float or None
        How far the part turns from pose A to pose B (degrees, the size of the motion that play eats into).
    """

    body: str
    role: str
    mass_g: float
    play_mm: float
    play_motor_deg: float
    angular_play_deg: float
    play_at_pose_b_mm: float | None
    range_lost_deg: float | None
    turn_deg: float | None = None

#: a part that may sit this many degrees off its pose at pose B (its angular play there) looks loose and
#: falls visibly short of the motion drawn (the paper's Elephant lost its range of motion so): the design and
#: the analysis say so
RANGE_LOST_NOTICEABLE_DEG = 5.0


@dataclass(frozen=True, eq=False)
class Analysis:
    """What the motor must give, what the bars carry and how far the parts wander.

    Attributes
    ----------
    mechanism : str
    settings : AnalysisSettings
    motor_deg : ndarray, shape (S,)
    gravity_torque_nmm : ndarray, shape (S,)
        Torque the motor gives against gravity alone, N*mm, positive when it works
        against gravity in its turning direction.
    torque_nmm : ndarray, shape (S,)
        The same with pin friction.
    body_ids : tuple of str
    body_torque_nmm : ndarray, shape (S, B)
        Each body's share of ``torque_nmm``: the rate of its potential energy and half
        the friction of each of its pins, all of it for a pin on the ground (the
        columns sum to ``torque_nmm``; the ground's is 0).
    joint_ids : tuple of str
    joint_force_n : ndarray, shape (S, J)
        Magnitude of every pin's force, with friction.
    parts : dict of str to PartLoad
    bars : dict of str to BarLoad
    pose_b_motor_deg : float or None
        The step closest to pose B (None when the mechanism has no pose B).
    clearance_mm : float
    play_steps : ndarray of int
        The steps at which the play was evaluated (every step, or every k-th for a large mechanism).
    inertia_g_mm2 : ndarray, shape (S,)
        The mechanism's inertia seen from the motor: kinetic energy = inertia x (motor speed)^2 / 2.
    """

    mechanism: str
    settings: AnalysisSettings
    motor_deg: np.ndarray
    gravity_torque_nmm: np.ndarray
    torque_nmm: np.ndarray
    body_ids: tuple[str, ...]
    body_torque_nmm: np.ndarray
    joint_ids: tuple[str, ...]
    joint_force_n: np.ndarray
    parts: dict[str, PartLoad]
    bars: dict[str, BarLoad]
    pose_b_motor_deg: float | None
    clearance_mm: float
    play_steps: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    inertia_g_mm2: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def peak_torque_nmm(self) -> float:
        """Largest torque the motor gives in its turning direction (N*mm; 0 if gravity always drives it)."""
        return float(max(np.max(self.torque_nmm, initial=0.0), 0.0))

    @property
    def peak_motor_deg(self) -> float:
        return float(self.motor_deg[int(np.argmax(self.torque_nmm))]) if len(self.motor_deg) else 0.0

    @property
    def rms_torque_nmm(self) -> float:
        return float(np.sqrt(np.mean(self.torque_nmm ** 2))) if len(self.torque_nmm) else 0.0

    @property
    def largest_braking_nmm(self) -> float:
        """Largest torque the motor must hold back with (where the weight drives the motion), N*mm, >= 0."""
        return float(max(-np.min(self.torque_nmm, initial=0.0), 0.0))

    @property
    def mass_g(self) -> float:
        return float(sum(part.mass_g for part in self.parts.values()))

    @property
    def worst_play(self) -> PartLoad | None:
        return max(self.parts.values(), key=lambda part: part.play_mm, default=None)

    @property
    def most_range_lost(self) -> PartLoad | None:
        """The part of the character that may fall furthest short of pose B (its angular play there)."""
        parts = [p for p in self.parts.values() if p.role == "component" and p.range_lost_deg is not None]
        return max(parts, key=lambda part: part.range_lost_deg, default=None)

    def play_warning(self) -> str | None:
        """A sentence when a part may sit visibly off its pose through the play of the pins
        (:data:`RANGE_LOST_NOTICEABLE_DEG`), with the way to lessen it (an option named by key in braces, see
        :mod:`chacra.wording`); else None. The play grows with the clearance: half of it halves the play."""
        part = self.most_range_lost
        if part is None or part.range_lost_deg < RANGE_LOST_NOTICEABLE_DEG:
            return None
        settings = self.settings
        tighter = round(settings.pin + (settings.hole - settings.pin) / 2, 3)
        # laser-cut holes hold about a tenth of a millimetre: a tighter fit than that is no advice (and a larger
        # safety angle is none either: it stiffens one rocker and may loosen the chain)
        fix = (f"holes of {tighter:g} mm ({{hole={tighter:g}}}) halve the play" if tighter - settings.pin >= 0.1 - 1e-9
               else "the parts drawn larger (longer arms) play less")
        return (f"at pose B {part.body} may sit up to {part.range_lost_deg:.0f} degrees off its pose through the play "
                f"of the pins (at worst, with {self.clearance_mm:g} mm of clearance per pin): it looks loose and "
                f"falls short of the motion drawn; {fix}")

    @property
    def most_loaded_bar(self) -> BarLoad | None:
        return max(self.bars.values(), key=lambda bar: max(bar.max_tension_n, bar.max_compression_n), default=None)

    @property
    def weakest_bar(self) -> BarLoad | None:
        compressed = [bar for bar in self.bars.values() if math.isfinite(bar.buckling_safety)]
        return min(compressed, key=lambda bar: bar.buckling_safety, default=None)

    def to_dict(self) -> dict:
        """The analysis as the JSON object of ``chacra analyze --json`` (see docs/formats.md)."""
        settings = self.settings
        worst, bar, weakest = self.worst_play, self.most_loaded_bar, self.weakest_bar
        return {
            "mechanism": self.mechanism,
            "settings": {"thickness_mm": settings.thickness, "density_g_cm3": settings.density,
                         "friction": settings.friction, "pin_mm": settings.pin, "hole_mm": settings.hole,
                         "modulus_mpa": settings.modulus, "steps": settings.steps},
            "motor_deg": _numbers(self.motor_deg),
            "gravity_torque_nmm": _numbers(self.gravity_torque_nmm),
            "torque_nmm": _numbers(self.torque_nmm),
            "peak_torque_nmm": _number(self.peak_torque_nmm),
            "peak_motor_deg": _number(self.peak_motor_deg),
            "rms_torque_nmm": _number(self.rms_torque_nmm),
            "mass_g": _number(self.mass_g),
            "clearance_mm": _number(self.clearance_mm),
            "pose_b_motor_deg": None if self.pose_b_motor_deg is None else _number(self.pose_b_motor_deg),
            "worst_play": None if worst is None else {"body": worst.body, "play_mm": _number(worst.play_mm)},
            "play_warning": self.play_warning(),
            "most_loaded_bar": None if bar is None else bar.body,
            "weakest_bar": None if weakest is None else weakest.body,
            "parts": {part.body: {
                "role": part.role, "mass_g": _number(part.mass_g), "play_mm": _number(part.play_mm),
                "play_motor_deg": _number(part.play_motor_deg), "angular_play_deg": _number(part.angular_play_deg),
                "play_at_pose_b_mm": None if part.play_at_pose_b_mm is None else _number(part.play_at_pose_b_mm),
                "range_lost_deg": None if part.range_lost_deg is None else _number(part.range_lost_deg),
                "turn_deg": None if part.turn_deg is None else _number(part.turn_deg)}
                for part in self.parts.values()},
            "bars": {bar.body: {
                "max_tension_n": _number(bar.max_tension_n), "max_compression_n": _number(bar.max_compression_n),
                "buckling_safety": _number(bar.buckling_safety) if math.isfinite(bar.buckling_safety) else None,
                "critical_load_n": _number(bar.critical_load_n), "length_mm": _number(bar.length_mm),
                "width_mm": _number(bar.width_mm), "tension_motor_deg": _number(bar.tension_motor_deg),
                "compression_motor_deg": _number(bar.compression_motor_deg)}
                for bar in self.bars.values()},
            "joints": {joint: {"max_force_n": _number(float(np.max(self.joint_force_n[:, j], initial=0.0)))}
                       for j, joint in enumerate(self.joint_ids)},
        }

    def describe(self, name: str | None = None) -> str:
        """A short report for people."""
        heading = (f"{name or self.mechanism}: {self.mass_g:.1f} g of plywood ({self.settings.thickness:g} mm, "
                   f"{self.settings.density:g} g/cm^3)")
        lines = [heading]
        lines.append(f"  motor torque: peak {self.peak_torque_nmm:.1f} N*mm at motor angle {self.peak_motor_deg:.0f} "
                     f"degrees, RMS {self.rms_torque_nmm:.1f} N*mm (friction {self.settings.friction:g}; against "
                     f"gravity alone peak {max(float(np.max(self.gravity_torque_nmm, initial=0.0)), 0.0):.1f} N*mm)")
        if self.largest_braking_nmm > 0:
            lines.append(f"  where the weight drives it, the motor holds back up to {self.largest_braking_nmm:.1f} N*mm")
        bar = self.most_loaded_bar
        if bar is not None:
            load = "tension" if bar.max_tension_n >= bar.max_compression_n else "compression"
            lines.append(f"  most loaded bar: {bar.body}, {max(bar.max_tension_n, bar.max_compression_n):.2f} N "
                         f"{load}")
        weakest = self.weakest_bar
        if weakest is not None:
            lines.append(f"  buckling: {weakest.body} is safe {weakest.buckling_safety:.0f} times over "
                         f"({weakest.max_compression_n:.2f} N of the {weakest.critical_load_n:.0f} N it takes)")
        worst = self.worst_play
        if worst is not None:
            lines.append(f"  play: {worst.body} can wander {worst.play_mm:.2f} mm (at motor angle "
                         f"{worst.play_motor_deg:.0f} degrees) with {self.clearance_mm:g} mm of clearance per pin")
            lost = [p for p in self.parts.values() if p.range_lost_deg is not None and p.role == "component"]
            if lost:
                most = max(lost, key=lambda p: p.range_lost_deg)
                lines.append(f"  at pose B {most.body} may fall {most.range_lost_deg:.2f} degrees short")
        warning = self.play_warning()
        if warning is not None:
            from chacra.wording import phrase

            lines.append(f"  warning: {phrase(warning)}")
        return "\n".join(lines)


def _number(value: float) -> float:
    return float(round(float(value), 6))


def _numbers(values: np.ndarray) -> list[float]:
    return [float(v) for v in np.round(np.asarray(values, dtype=float), 6)]


# -- the parts' material ------------------------------------------------------------------------------------------

def shapes_of(mechanism: Mechanism, settings: AnalysisSettings, outline_of) -> dict[str, PartShape]:
    """Every body's material: its outline, or ``outline_of(pins)`` for a body without one, less a hole at
    every pin.

    Parameters
    ----------
    outline_of : callable
        ``outline_of(pins : (n, 2) float) -> (m, 2) float``: the outline of a body that has none of its own.
    """
    points = pin_points(mechanism)
    shapes = {}
    for body in mechanism.bodies:
        holes = points[body.id]
        outline = body.outline
        if outline is None or len(outline) < 3:
            outline = outline_of(holes)
        shapes[body.id] = PartShape(np.asarray(outline, dtype=float), holes, settings.hole)
    return shapes


def default_shapes(mechanism: Mechanism, settings: AnalysisSettings) -> dict[str, PartShape]:
    """Every body's material: its outline, or for a body without one the convex hull of its pins grown by half
    the bar width (a rounded slot for a bar), less a hole at every pin."""
    from shapely.geometry import MultiPoint

    def rounded_slot(holes: np.ndarray) -> np.ndarray:
        seeds = holes if len(holes) else np.zeros((1, 2))
        grown = MultiPoint([tuple(p) for p in seeds]).convex_hull.buffer(settings.bar_width / 2, quad_segs=8)
        return np.asarray(grown.exterior.coords, dtype=float)[:-1]

    return shapes_of(mechanism, settings, rounded_slot)


# -- the analysis --------------------------------------------------------------------------------------------------

class _Structure:
    """The constraint Jacobian's entries at every step, in the order of :class:`ConstraintSystem`'s equations."""

    def __init__(self, kinematics: Kinematics, angles: np.ndarray) -> None:
        compiled = kinematics.compiled
        system = kinematics.system
        self.system = system
        column = system.column
        rows, columns, values = [], [], []
        steps = angles.shape[0]
        # where the theta entries of the pin rows are: friction adds to them (see _friction_values)
        self.theta_joints, self.theta_signs, self.theta_x, self.theta_y = [], [], [], []
        offset = 0
        for bodies, points, sign in ((compiled.joint_body_a, compiled.joint_point_a, 1.0),
                                     (compiled.joint_body_b, compiled.joint_point_b, -1.0)):
            base = column[bodies]
            joints = np.flatnonzero(base >= 0)
            if not len(joints):
                continue
            turned = angles[:, bodies[joints]]
            c, s = np.cos(turned), np.sin(turned)
            px, py = points[joints, 0], points[joints, 1]
            rotated_x, rotated_y = c * px - s * py, s * px + c * py  # (S, k)
            # d(R p)/d(theta) = (-(R p)_y, (R p)_x); d/d(t) = identity
            rows += [2 * joints, 2 * joints + 1, 2 * joints, 2 * joints + 1]
            columns += [base[joints], base[joints], base[joints] + 1, base[joints] + 2]
            ones = np.full((steps, len(joints)), sign)
            values += [-sign * rotated_y, sign * rotated_x, ones, ones]
            count = len(joints)
            self.theta_joints.append(joints)
            self.theta_signs.append(np.full(count, sign))
            self.theta_x.append(offset + np.arange(count))
            self.theta_y.append(offset + count + np.arange(count))
            offset += 4 * count
        angle_rows, angle_columns, angle_values = _angle_entries(kinematics)
        rows.append(angle_rows)
        columns.append(angle_columns)
        values.append(np.broadcast_to(angle_values, (steps, len(angle_values))))
        self.rows = np.concatenate(rows).astype(int)
        self.columns = np.concatenate(columns).astype(int)
        self.values = np.concatenate(values, axis=1)
        self.shape = (system.n_equations, system.n_variables)
        def join(parts, kind):
            return np.concatenate(parts).astype(kind) if parts else np.zeros(0, dtype=kind)

        self.theta_joints, self.theta_signs = join(self.theta_joints, int), join(self.theta_signs, float)
        self.theta_x, self.theta_y = join(self.theta_x, int), join(self.theta_y, int)


def _angle_entries(kinematics: Kinematics):
    """The constant entries of the gear rows and the motor row: the solver's own (one truth for the Jacobian)."""
    system = kinematics.system
    if not system.include_motor:
        raise ValueError("the statics needs the motor's row in the constraint system")
    return system.angle_entries()


def jacobians(kinematics: Kinematics, angles: np.ndarray) -> BatchedJacobian:
    """The constraint Jacobian (motor included) at the body angles (S, B), batched."""
    structure = _Structure(kinematics, angles)
    return BatchedJacobian(structure.rows, structure.columns, structure.values, structure.shape)


def analyze_mechanism(mechanism: Mechanism, settings: AnalysisSettings | None = None,
                      shapes: dict[str, PartShape] | None = None) -> Analysis:
    """Forces, motor torque, bar loads and play over one motor revolution from pose A.

    Parameters
    ----------
    mechanism : Mechanism
    settings : AnalysisSettings, optional
    shapes : dict of str to PartShape, optional
        Every body's material (default :func:`default_shapes`).

    Raises
    ------
    DegreesOfFreedomError
        When the motor does not determine the mechanism.
    LockError
        When it cannot turn a full revolution.
    """
    settings = settings or AnalysisSettings()
    shapes = shapes or default_shapes(mechanism, settings)
    kinematics = Kinematics(mechanism)
    kinematics.require_one_degree_of_freedom()
    motor_deg = motor_angles(settings.steps)
    trace = kinematics.trace(np.radians(motor_deg))
    if trace.locked is not None:
        raise lock_error(mechanism, trace.locked)
    compiled = kinematics.compiled
    system = kinematics.system
    angles, positions = trace.angles, trace.positions  # (S, B), (S, B, 2)
    masses = [mass_properties(shapes[body_id], settings.thickness, settings.density) for body_id in compiled.body_ids]
    structure = _Structure(kinematics, angles)
    jacobian = BatchedJacobian(structure.rows, structure.columns, structure.values, structure.shape).factorize()
    steps = len(motor_deg)
    motor_row = system.n_equations - 1

    # generalized gravity forces: Q = -dV/dx, V = m g y_centroid (N, mm)
    free = system.free_bodies
    weight = np.array([masses[b].mass_g for b in free]) * 1e-3 * GRAVITY  # N
    centroid = np.array([masses[b].centroid for b in free]).reshape(-1, 2)
    turned = angles[:, free]
    rotated_x = np.cos(turned) * centroid[:, 0] - np.sin(turned) * centroid[:, 1]
    gravity = np.zeros((steps, system.n_variables))
    gravity[:, 0::3] = -weight * rotated_x
    gravity[:, 2::3] = -weight

    unit_motor = np.zeros((steps, system.n_equations))
    unit_motor[:, motor_row] = 1.0
    velocity = jacobian.solve(unit_motor)  # dx / dmotor, (S, n)
    rotated_y = np.sin(turned) * centroid[:, 0] + np.cos(turned) * centroid[:, 1]
    turning_rate = velocity[:, 0::3]
    centroid_rate_x = velocity[:, 1::3] - turning_rate * rotated_y
    centroid_rate_y = velocity[:, 2::3] + turning_rate * rotated_x
    grams = np.array([masses[b].mass_g for b in free])
    own_inertia = np.array([masses[b].inertia_g_mm2 for b in free])
    # the mechanism's inertia seen from the motor, g*mm^2: kinetic energy = 1/2 inertia (dmotor/dt)^2
    reflected = (grams * (centroid_rate_x ** 2 + centroid_rate_y ** 2) + own_inertia * turning_rate ** 2).sum(axis=1)
    body_rate = np.zeros((steps, compiled.body_count))  # d(theta) / dmotor of every body
    body_rate[:, free] = velocity[:, 0::3]
    relative_rate = body_rate[:, compiled.joint_body_b] - body_rate[:, compiled.joint_body_a]  # (S, J)

    multipliers = jacobian.solve_transposed(-gravity)
    gravity_torque = multipliers[:, motor_row].copy()
    friction_torque = np.zeros((steps, compiled.joint_count))
    if settings.friction > 0 and compiled.joint_count:
        multipliers, friction_torque = _with_friction(jacobian, structure, gravity, multipliers, relative_rate,
                                                      settings, motor_deg)
    torque = multipliers[:, motor_row]
    pin_force = multipliers[:, :2 * compiled.joint_count].reshape(steps, compiled.joint_count, 2)
    joint_force = np.hypot(pin_force[..., 0], pin_force[..., 1])

    # each body's share: the rate of its potential energy, and half the friction power of each of its pins
    shares = np.zeros((steps, compiled.body_count))
    potential_rate = -(gravity * velocity).reshape(steps, -1, 3).sum(axis=2)
    shares[:, free] = potential_rate
    dissipated = friction_torque * np.abs(relative_rate) if settings.friction > 0 else np.zeros_like(relative_rate)
    # a pin's friction is shared by its two bodies, or all the moving one's when the other is the ground
    on_ground_a = compiled.joint_body_a == compiled.ground
    on_ground_b = compiled.joint_body_b == compiled.ground
    part_a = np.where(on_ground_a, 0.0, np.where(on_ground_b, 1.0, 0.5))
    np.add.at(shares.T, compiled.joint_body_a, (part_a * dissipated).T)
    np.add.at(shares.T, compiled.joint_body_b, ((1.0 - part_a) * dissipated).T)

    pose_b = _pose_b_step(mechanism, compiled, angles, positions)
    points = pin_points(mechanism)
    bars = bar_loads(mechanism, compiled, angles, pin_force, points, shapes, settings, motor_deg)
    vertices = {body_id: part_vertices(shapes[body_id].outline) for body_id in compiled.body_ids}
    characters = {b for b, body in enumerate(mechanism.bodies) if body.role == "component"}
    wander: PlayResult = play(jacobian, system, compiled, angles, vertices, settings.clearance, pose_b, characters)
    parts = {}
    for b, body_id in enumerate(compiled.body_ids):
        body = mechanism.bodies[b]
        at_b = None if pose_b is None else float(wander.at_pose_b[b])
        lost = None if pose_b is None else float(np.degrees(wander.angular_at_pose_b[b]))
        # (the angles may wrap: the turn is the shorter way round, as a part's between its poses always is)
        turn = None if pose_b is None else math.degrees(abs(math.remainder(angles[pose_b, b] - angles[0, b], math.tau)))
        parts[body_id] = PartLoad(body_id, body.role, masses[b].mass_g, float(wander.play[b]),
                                  float(motor_deg[wander.worst_step[b]]), float(np.degrees(wander.angular[b])),
                                  at_b, lost, turn)
    return Analysis(mechanism.character, settings, motor_deg, gravity_torque, np.array(torque), compiled.body_ids,
                    shares, compiled.joint_ids, joint_force, parts, bars,
                    None if pose_b is None else float(motor_deg[pose_b]), settings.clearance, wander.steps,
                    reflected)


def _with_friction(jacobian: BatchedJacobian, structure: _Structure, gravity: np.ndarray, multipliers: np.ndarray,
                   relative_rate: np.ndarray, settings: AnalysisSettings, motor_deg: np.ndarray):
    """The equilibrium with Coulomb friction at the pins: multipliers (S, m) and friction torques (S, J).

    The friction torque ``mu r |F_j|`` is linear in the pin's multiplier once the
    force's direction is known: ``|F_j| = f_j . lambda_j`` with ``f_j`` its unit
    direction. Put into the matrix (the theta entries of the pin's rows, which the
    structure has already), the equilibrium stays one block-triangular solve,
    which also holds where friction feeds back on itself more than a simple
    iteration would bear; the directions are taken from the previous solve until
    they settle.

    Raises
    ------
    FrictionLockError
        Where no pin forces agree with their own friction: the motor cannot turn it.
    """
    pins = relative_rate.shape[1]
    steps = len(motor_deg)
    arm = settings.friction * settings.pin / 2  # mm: friction torque per newton of pin force
    turning = np.sign(relative_rate)
    joints, signs = structure.theta_joints, structure.theta_signs
    frictionless = multipliers[:, :2 * pins].reshape(steps, pins, 2)
    scale = max(float(np.hypot(frictionless[..., 0], frictionless[..., 1]).max(initial=0.0)), 1e-12)
    for _ in range(_FRICTION_PASSES):
        force = multipliers[:, :2 * pins].reshape(steps, pins, 2)
        magnitude = np.hypot(force[..., 0], force[..., 1])
        direction = force / np.maximum(magnitude, 1e-300)[..., None]
        values = structure.values.copy()
        # on body b against its turning relative to body a, the opposite on body a (signs: +1 a, -1 b)
        weight = signs * turning[:, joints] * arm
        values[:, structure.theta_x] += weight * direction[:, joints, 0]
        values[:, structure.theta_y] += weight * direction[:, joints, 1]
        multipliers = jacobian.with_values(values).solve_transposed(-gravity)
    force = multipliers[:, :2 * pins].reshape(steps, pins, 2)
    magnitude = np.hypot(force[..., 0], force[..., 1])
    along = np.sum(force * direction, axis=-1)
    reversed_ = (along < -0.01 * magnitude) & (magnitude > 1e-3 * scale)
    broken = ~np.all(np.isfinite(multipliers), axis=1) | np.any(reversed_, axis=1) \
        | (magnitude.max(axis=1, initial=0.0) > _LOCK_GROWTH * scale)
    if np.any(broken):
        step = int(np.flatnonzero(broken)[0])
        raise FrictionLockError(float(motor_deg[step]), settings.friction, settings.pin, scale)
    return multipliers, arm * magnitude


class FrictionLockError(KinematicsError):
    """Friction at the pins locks the mechanism: no motor torque turns it past ``motor_deg``.

    Parameters
    ----------
    motor_deg : float
    friction, pin : float
        The coefficient and the pin diameter (mm) of the analysis.
    largest_force_n : float
        The largest pin force against gravity alone.
    """

    def __init__(self, motor_deg: float, friction: float, pin: float, largest_force_n: float) -> None:
        self.motor_deg = motor_deg
        self.friction = friction
        self.pin = pin
        self.largest_force_n = largest_force_n
        super().__init__(str(self))

    def __str__(self) -> str:
        return self.in_terms("cli")

    def in_terms(self, audience: str) -> str:
        """The message with its advice named for ``audience``: ``"cli"`` or ``"page"`` (see :mod:`chacra.wording`)."""
        from chacra.wording import phrase

        return (f"friction at the pins locks the mechanism near motor angle {self.motor_deg:.1f} degrees: with "
                f"friction {self.friction:g} on {self.pin:g} mm pins no motor torque turns it (the weight alone puts "
                f"up to {self.largest_force_n:.2g} N on a pin); its driving arms are too short for their loads: "
                + phrase("raise {alpha}, or use smoother pins", audience))


def _pose_b_step(mechanism: Mechanism, compiled, angles: np.ndarray, positions: np.ndarray) -> int | None:
    """The step where the components come closest to their pose B (largest vertex distance), or None."""
    error = None
    for b, body in enumerate(mechanism.bodies):
        if body.role != "component" or body.pose_b is None or b == compiled.ground:
            continue
        local = body.outline if body.outline is not None and len(body.outline) else np.zeros((1, 2))
        local = local[:, 0] + 1j * local[:, 1]
        target = body.pose_b.apply(np.column_stack([local.real, local.imag]))
        target = target[:, 0] + 1j * target[:, 1]
        placed = (positions[:, b, 0] + 1j * positions[:, b, 1])[:, None] + np.exp(1j * angles[:, b])[:, None] * local
        distance = np.abs(placed - target).max(axis=1)
        error = distance if error is None else np.maximum(error, distance)
    return None if error is None else int(np.argmin(error))
