"""The model contract (``swimrs.Model``'s docstring): a model without a boundary refuses what
needs one with a ``NoBoundaryError`` that says why, never an ``AttributeError``; messages print
numbers short."""

from __future__ import annotations

import numpy as np
import pytest

import swimrs
from swimrs import fluid, gaits, paper

T = 2 * np.pi


@pytest.fixture(scope="module")
def closed():
    cf = paper.ClosedFormModel()
    return cf, cf.simulate(gaits.Circle((0, 1), 0.1, T, 3), 1.0, t_eval=[0.0, 0.5, 1.0])


CALLS = {
    "fluid_velocity": lambda m, tr: m.fluid_velocity(tr, 0.5, [3.0 + 0j]),
    "fluid_potential": lambda m, tr: m.fluid_potential(tr, 0.5, [3.0 + 0j]),
    "stream_function": lambda m, tr: m.stream_function(tr, 0.5, [3.0 + 0j]),
    "pressure": lambda m, tr: m.pressure(tr, 0.5),
    "hydrodynamic_force": lambda m, tr: m.hydrodynamic_force(tr, 0.5),
    "flow": lambda m, tr: m.flow(tr, 0.5),
    "shape_metric": lambda m, tr: m.shape_metric([0.1, 0.2, 0.3]),
    "stroke_energy": lambda m, tr: m.stroke_energy(gaits.Circle((0, 1), 0.1, T, 3)),
    "fluid.flow": lambda m, tr: fluid.flow(m, tr, 0.5),
    "fluid.Flow": lambda m, tr: fluid.Flow(m, [0.0, 0.0, 0.0]),
    "fluid.kinematics": lambda m, tr: fluid.kinematics(m, tr, 1),
    "fluid.hydrodynamic_force": lambda m, tr: fluid.hydrodynamic_force(m, tr, 0.5),
    "fluid.body_momentum_rate": lambda m, tr: fluid.body_momentum_rate(m, tr, 0.5),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_the_closed_form_refuses_what_needs_a_boundary_in_words(closed, name):
    model, traj = closed
    try:
        CALLS[name](model, traj)
    except AttributeError as e:  # the defect this contract removes
        pytest.fail(f"{name} raised AttributeError: {e}")
    except swimrs.NoBoundaryError as e:
        assert isinstance(e, swimrs.InputError) and isinstance(e, swimrs.SwimrsError)
        assert str(e).startswith("the closed-form model has no boundary: ")
        assert "swimrs.Swimmer" in str(e)
    else:
        pytest.fail(f"{name} did not refuse")


def test_the_contract_says_which_models_have_a_boundary():
    assert swimrs.Swimmer.has_boundary and not paper.ClosedFormModel.has_boundary
    assert not swimrs.Model.has_boundary
    doc = swimrs.Model.__doc__ or ""
    for name in ("simulate", "holonomy", "phases", "control_core", "shape_metric", "pressure"):
        assert name in doc, name
    # something that is not a model at all is told so
    with pytest.raises(swimrs.InputError, match="needs a model with a boundary"):
        fluid.Flow(object(), [])


def test_a_swimmer_still_serves_the_fluid():
    sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    tr = sw.simulate(gaits.Circle((0, 1), 0.1, T, 2), 1.0, impulse=(0.2, 0, 0), t_eval=[0, 0.5, 1])
    assert sw.hydrodynamic_force(tr, 0.5).shape == (3,)
    # the model's flow is the fluid module's, force and all
    f = sw.flow(tr, 0.5)
    assert isinstance(f, fluid.Flow)
    np.testing.assert_array_equal(f.force(), sw.hydrodynamic_force(tr, 0.5))
    assert swimrs.Swimmer.pressure.__doc__ is None  # documented once, on the contract
    assert "Bernoulli" in (swimrs.Swimmer.pressure.__doc__ or swimrs.Model.pressure.__doc__)


def test_messages_print_numbers_short():
    sw = swimrs.Swimmer(swimrs.ConformalShape(m=1), mass=1.0, fluid_density=1.0)
    tr = sw.simulate(gaits.Circle((0, 1), 0.1, T, 2), 1.0, t_eval=[0.0, 1.0])
    with pytest.raises(swimrs.InputError) as e:
        sw.hydrodynamic_force(tr, np.float64(1.5))  # between output times is fine, after is not
    msg = str(e.value)
    assert "t=1.5 is outside the trajectory's span [0, 1]" in msg
    assert "np.float64" not in msg
