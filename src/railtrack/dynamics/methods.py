"""The solver registry: every ``solver.method`` is a :class:`Solver` class that states what it supports.

:func:`railtrack.dynamics.run.simulate` builds the track, the wheel paths, the contact law,
the zone operators and the path flexibilities once, then asks :func:`solver_for` for the
class registered for the model's ``solver.method`` and its number of wheels. A solver
integrates only: it gets those pieces in its constructor and returns an
:class:`~railtrack.dynamics.result.InteractionResult` from :meth:`Solver.run`.

Adding a solver (see docs/extending.md): one new class, decorated with
:func:`register_solver`, in a module imported by :mod:`railtrack.dynamics.run`.
"""

from __future__ import annotations

from typing import ClassVar

from railtrack.dynamics.contact import CONTACT_LAWS
from railtrack.dynamics.guards import keep_first_steps
from railtrack.errors import ModelError
from railtrack.model.keys import MODEL_SPEC

#: every contact law and every excitation a solver may support: the registered laws, the irregularity kinds
#: of the model keys and "flat" (a wheel flat)
ALL_CONTACT_LAWS = frozenset(CONTACT_LAWS)
ALL_EXCITATIONS = frozenset(MODEL_SPEC["irregularity"]["kind"].choices) | {"flat"}


class Solver:
    """Interface of a time (or frequency) domain solver of the wheel-track interaction.

    Class attributes (what it supports; :func:`solver_for` refuses a model outside them):

    ``method``
        the value of ``solver.method`` it answers to;
    ``vehicle``
        False: one wheel (``vehicle.wheels`` unset); True: several wheels;
    ``contact_laws``
        the ``wheel.contact`` laws it solves;
    ``excitations``
        the ``irregularity.kind`` values it handles, plus ``"flat"`` for a wheel flat;
    ``hybrid_interaction``
        True: it honours ``solver.residual_interaction = false`` (the paper's hybrid: the residual
        flexibility in the stresses, not in the wheel-rail interaction); False: it refuses it;
    ``finite_track``
        True: it integrates the finite track in time and gets the pieces below; False: it needs none
        of them (the periodic steady state on the infinite track) and the driver calls
        :meth:`run_model` with the parsed model instead.

    The constructor takes ``(track, path, model, contact, info, ops, flexes)``: the
    :class:`~railtrack.track.assembly.TrackModel`, the wheel path
    (:class:`~railtrack.dynamics.path.WheelPath`, or
    :class:`~railtrack.dynamics.vehicle.VehiclePath` for a vehicle), the parsed model, the
    contact law (:mod:`railtrack.dynamics.contact`), the run's ``info`` dict (add timings and
    figures to it), the zone's stress operators and one
    :class:`~railtrack.dynamics.path.PathFlexibility` per wheel.
    """

    method: ClassVar[str]
    vehicle: ClassVar[bool] = False
    contact_laws: ClassVar[frozenset] = ALL_CONTACT_LAWS
    excitations: ClassVar[frozenset] = ALL_EXCITATIONS
    hybrid_interaction: ClassVar[bool] = False
    finite_track: ClassVar[bool] = True

    @classmethod
    def run_model(cls, model):
        """``finite_track = False``: the whole run from the parsed model; an InteractionResult."""
        raise NotImplementedError

    @classmethod
    def refuse(cls, model) -> None:
        """ModelError for what this solver cannot run, with its own reasons (before the generic checks)."""

    def __init__(self, track, path, model, contact, info, ops, flexes):
        self.track, self.path, self.model, self.contact, self.info = track, path, model, contact, info
        self.ops, self.flexes = ops, flexes
        self.flex = flexes[0]  # the (first) wheel's path flexibility

    def guard(self) -> dict:
        """Numerical-regime checks of this solver before the run (raise or warn); figures for ``info``."""
        return {}

    def keep_first_steps(self, n: int) -> None:
        """``railtrack check``: cut every per-step array to the first ``n`` steps."""
        keep_first_steps(n, self.path, self, *self.flexes)

    def check_accuracy(self, result) -> dict:
        """After a full run: an a-posteriori accuracy check of ``result`` (warn); figures for ``info``."""
        return {}

    def run(self):
        """Integrate; returns the :class:`~railtrack.dynamics.result.InteractionResult`."""
        raise NotImplementedError

    def truncated_static_stresses(self, F0):
        """Zone stresses of a truncated basis under F0 at every step (``solver.residual: false``), or None."""
        return None


#: (method, vehicle) -> solver class
SOLVERS: dict[tuple[str, bool], type[Solver]] = {}


def register_solver(cls: type[Solver]) -> type[Solver]:
    """Class decorator: make ``cls`` the solver of ``(cls.method, cls.vehicle)``."""
    key = (cls.method, cls.vehicle)
    if key in SOLVERS:
        raise ValueError(f"solver {key} registered twice: {SOLVERS[key].__name__} and {cls.__name__}")
    SOLVERS[key] = cls
    return cls


def excitations_of(model) -> set[str]:
    """The excitations a model asks for: its ``irregularity.kind`` and ``"flat"`` for any wheel flat."""
    out = {model.irregularity.kind}
    if any(wh.flat_length > 0 for wh in model.wheels):
        out.add("flat")
    return out


def solver_for(model) -> type[Solver]:
    """The registered solver class for a parsed model; ModelError naming the key if none supports it."""
    method, vehicle = model.solver.method, model.vehicle.wheels is not None
    cls = SOLVERS.get((method, vehicle))
    if cls is None:
        which = "several wheels (vehicle.wheels)" if vehicle else "one wheel"
        have = sorted(m for m, v in SOLVERS if v == vehicle)
        raise ModelError(f"solver.method = {method!r} does not run {which}: use one of {have}")
    cls.refuse(model)
    if model.wheel.contact not in cls.contact_laws:
        raise ModelError(
            f"solver.method = {method!r} does not support wheel.contact = {model.wheel.contact!r}: "
            f"use one of {sorted(cls.contact_laws)}"
        )
    if not model.solver.residual_interaction and not cls.hybrid_interaction:
        which = "several wheels (vehicle.wheels)" if vehicle else "one wheel"
        have = sorted(
            f"{c.method} ({'several wheels' if v else 'one wheel'})"
            for (m, v), c in SOLVERS.items()
            if c.hybrid_interaction
        )
        raise ModelError(
            f"solver.residual_interaction = false (the paper's hybrid) is not supported by solver.method = {method!r} "
            f"with {which}: only {have}; leave vehicle.wheels out or set solver.residual_interaction = true"
        )
    missing = excitations_of(model) - cls.excitations
    if missing:
        raise ModelError(
            f"solver.method = {method!r} does not support the excitations {sorted(missing)} "
            f"(irregularity.kind / wheel.flat_length): it handles {sorted(cls.excitations)}"
        )
    return cls
