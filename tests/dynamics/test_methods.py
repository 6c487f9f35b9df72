"""The solver and contact-law registries: what is registered, what each refuses, and a new law's path."""

import numpy as np
import pytest

from railtrack.dynamics import methods
from railtrack.dynamics.contact import CONTACT_LAWS, ContactLaw, HertzContact, contact_law
from railtrack.dynamics.run import simulate
from railtrack.dynamics.vehicle import solve_contacts
from railtrack.errors import ModelError
from railtrack.model.keys import MODEL_SPEC
from railtrack.model.typed import parse_model


@pytest.mark.verifies(
    section="contact",
    claim="every `wheel.contact` and `solver.method` choice has its registered class for one wheel and for a "
    "vehicle; a method without a vehicle class would be refused naming vehicle.wheels",
    reference="identity",
    tolerance="exact",
)
def test_every_method_and_contact_key_has_a_registered_class(monkeypatch):
    """solver.method and wheel.contact choices of the model keys are exactly the registered classes."""
    methods_in_spec = set(MODEL_SPEC["solver"]["method"].choices)
    assert {m for m, v in methods.SOLVERS if not v} == methods_in_spec
    assert {m for m, v in methods.SOLVERS if v} == methods_in_spec  # periodic too: railtrack.dynamics.periodic_vehicle
    two = {"wheel": {"entry_bay": 5.0, "exit_bay": 33.0}, "vehicle": {"wheels": [{"offset": 0.0}, {"offset": 2.4}]}}
    monkeypatch.delitem(methods.SOLVERS, ("periodic", True))  # a method without its vehicle class
    with pytest.raises(ModelError, match=r"does not run several wheels \(vehicle.wheels\)"):
        methods.solver_for(parse_model({**two, "solver": {"method": "periodic"}}))
    assert set(CONTACT_LAWS) == set(MODEL_SPEC["wheel"]["contact"].choices)
    for name, cls in CONTACT_LAWS.items():
        assert cls.name == name and issubclass(cls, ContactLaw)


@pytest.mark.verifies(
    section="contact",
    claim="a solver is refused, naming the key, for a contact law, excitation or wheel count it does not support",
    reference="identity",
    tolerance="exact",
)
def test_solver_for_refuses_what_a_solver_does_not_support(monkeypatch):
    """A registered solver that supports less than the model asks for is refused with the key named."""

    class Narrow(methods.Solver):
        method = "modal"
        contact_laws = frozenset({"linear"})
        excitations = frozenset({"none"})

    monkeypatch.setitem(methods.SOLVERS, ("modal", False), Narrow)
    with pytest.raises(ModelError, match=r"does not support wheel.contact = 'hertz'"):
        methods.solver_for(parse_model({}))
    lin = parse_model({"wheel": {"contact": "linear"}, "irregularity": {"kind": "sinusoidal"}})
    with pytest.raises(ModelError, match=r"does not support the excitations \['sinusoidal'\]"):
        methods.solver_for(lin)
    monkeypatch.delitem(methods.SOLVERS, ("direct", False))
    with pytest.raises(ModelError, match=r"solver.method = 'direct' does not run one wheel"):
        simulate({"solver": {"method": "direct"}})


@pytest.mark.verifies(
    section="contact",
    claim="a nonlinear law with several wheels goes through its own scalar solve (Gauss-Seidel), not a linear solve",
    reference="residual of the coupled equations",
    tolerance="1e-9",
)
def test_a_new_nonlinear_law_is_solved_as_nonlinear_with_several_wheels():
    """solve_contacts asks the law for its linearity: a (test-only) cubic law goes through its own scalar
    solve in the Gauss-Seidel sweeps, never through the linear solve, and satisfies D - B F = delta(F)."""

    class Cubic(ContactLaw):
        name, linear, can_separate = "cubic", False, True
        k = 1e9

        def deformation(self, F):
            return np.cbrt(max(F, 0.0) / self.k)

        def solve(self, D, beta, g, guess=None):
            if D <= 0.0:
                return 0.0
            lo, hi = 0.0, D / (beta + g) if beta + g > 0 else self.k * D**3
            for _ in range(200):  # bisection on the increasing D - (beta + g) F - delta(F)
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if D - (beta + g) * mid - self.deformation(mid) > 0 else (lo, mid)
            return 0.5 * (lo + hi)

    B = np.array([[2e-9, 3e-10], [3e-10, 2.5e-9]])
    D = np.array([3e-4, 2.5e-4])
    F = solve_contacts(Cubic(), D, B, np.array([1e5, 1e5]))
    law = Cubic()
    residual = D - B @ F - np.array([law.deformation(f) for f in F])
    assert np.all(np.abs(residual) <= 1e-9 * D)
    lin = np.linalg.solve(B, D)  # what a linear (rigid) solve would give: far off
    assert np.all(np.abs(F - lin) > 0.01 * lin)


@pytest.mark.verifies(
    section="contact",
    claim="the contact law of a wheel section and its stiffness linearised at F₀",
    reference="analytical",
    tolerance="1e-12",
)
def test_contact_law_of_a_wheel_section_and_its_stiffness():
    w = parse_model({}).wheel
    law = contact_law(w)
    assert isinstance(law, HertzContact) and law.can_separate and not law.linear
    assert law.stiffness(w.static_load) == pytest.approx(1.5 * w.hertz_constant ** (2 / 3) * w.static_load ** (1 / 3))
    assert contact_law(parse_model({"wheel": {"contact": "rigid"}}).wheel).stiffness(1.0) == float("inf")
