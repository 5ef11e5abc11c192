"""Trajectories and the simulation driver (``swimrs.trajectory``): the options of ``simulate``
and ``simulate_many``, output sizes counted before allocating, partial results of failed runs,
the net motion, and files (save, load, CSV) written atomically."""

from __future__ import annotations

import os
import zipfile

import numpy as np
import pytest

import swimrs
from conftest import ALLOWED, BIG, EXTREME, absurd_params, assert_refused, extreme_params
from swimrs import gaits, paper

T = 2 * np.pi
SW = swimrs.Swimmer(swimrs.ConformalShape(1))
G = gaits.Circle((0, 1), 0.1, T, 2)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"t_end": 0.0}, "t_end=0"),
        ({"t_end": -1.0}, "t_end=-1"),
        ({"t_end": np.inf}, "t_end=inf"),
        ({"rtol": 0.0}, "rtol=0"),
        ({"rtol": -1e-3}, "rtol=-0.001"),
        ({"atol": -1.0}, "atol=-1"),
        ({"method": "euler"}, '"euler"'),
        ({"max_steps": 0}, "max_steps=0"),
        ({"step": -0.1}, "step=-0.1"),
        ({"impulse": (1.0, np.nan, 0.0)}, "entry 4 is NaN"),
        ({"impulse": (1.0, 0.0)}, "3 entries"),
        ({"pose": "here"}, "real numbers"),
        ({"t_eval": [0.0, 2.0, 1.0]}, "output time 2"),
        ({"t_eval": [np.nan]}, "output time 0"),
    ],
)
def test_bad_simulation_options(kwargs, match):
    args = {"t_end": 1.0, **kwargs}
    with pytest.raises(swimrs.SwimrsError, match=match):
        SW.simulate(G, **args)


def test_atol_zero_is_refused_with_a_reason():
    for run in (SW.simulate, SW.simulate_many):
        with pytest.raises(swimrs.InputError, match=r"atol=0.0 must be finite and in \(0, .*"):
            run(G, 1.0, atol=0.0)


def test_output_times_are_counted_before_allocating():
    with pytest.raises(swimrs.InputError) as e:
        SW.simulate(G, 1e9)
    msg = str(e.value)
    assert "output times" in msg and "GiB, above the output limit of 8 GiB" in msg, msg
    assert "swimrs.set_output_limit" in msg
    with pytest.raises(swimrs.InputError, match=r"x 100000 items would need .* GiB"):
        SW.simulate_many([G] * 100_000, 1e4)
    with pytest.raises(swimrs.InputError, match=r"net_motion\(period=1e-09\): 1e\+09 periods"):
        SW.simulate(G, 1.0).net_motion(1e-9)


def test_empty_trajectory():
    tr = swimrs.Trajectory(np.zeros(0), np.zeros((0, 8)), np.zeros((0, 2)), period=1.0)
    assert repr(tr) == "Trajectory(times=0, n=2)" and len(tr) == 0
    assert "invariant drift" not in tr._repr_html_()  # nothing to measure on no times
    assert tr.pose.shape == (0, 3) and tr.spatial_impulse.shape == (0, 2)
    with pytest.raises(swimrs.InputError, match="net_motion needs .* it is empty"):
        tr.net_motion()
    with pytest.raises(swimrs.InputError, match="invariant_drift needs .* it is empty"):
        tr.invariant_drift()
    with pytest.raises(swimrs.InputError, match=r"state must have shape \(3, 6 \+ n\)"):
        swimrs.Trajectory(np.zeros(3), np.zeros((2, 8)), np.zeros((2, 2)))
    with pytest.raises(swimrs.InputError, match=r"shape_velocity must have shape \(2, 2\)"):
        swimrs.Trajectory(np.zeros(2), np.zeros((2, 8)), np.zeros((2, 3)))


def test_net_motion_agrees_with_the_poses():
    tr = SW.simulate(gaits.Circle((0, 1), 0.2, T, 2), 3 * T)
    net = tr.net_motion()
    assert net.shape == (3, 3)
    k = [np.argmin(abs(tr.t - p * T)) for p in range(4)]
    for p in range(3):
        a, b = tr.pose[k[p]], tr.pose[k[p + 1]]
        c, s = np.cos(a[2]), np.sin(a[2])
        d = b - a
        np.testing.assert_allclose(net[p], [c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]])


def test_save_and_load_paths(tmp_path):
    tr = SW.simulate(G, 1.0, phases=True)
    written = tr.save(tmp_path / "noext")
    assert written == tmp_path / "noext.npz" and written.exists()
    back = swimrs.Trajectory.load(tmp_path / "noext")
    np.testing.assert_array_equal(back.state, tr.state)
    np.testing.assert_array_equal(back.phases, tr.phases)
    assert back.period == tr.period and back.stats == tr.stats
    with pytest.raises(swimrs.InputError, match=r"'.*x.csv' must end in .npz"):
        tr.save(str(tmp_path / "x.csv"))
    assert not (tmp_path / "x.csv").exists() and not (tmp_path / "x.csv.npz").exists()
    assert sorted(os.listdir(tmp_path)) == ["noext.npz"]  # no temporary files left


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    tr = SW.simulate(G, 1.0)
    target = tmp_path / "trajectory.npz"

    def broken(fh, **arrays):
        fh.write(b"PK partial")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez", broken)
    with pytest.raises(swimrs.InputError, match="cannot write .*No space left"):
        tr.save(target)
    assert os.listdir(tmp_path) == []
    with pytest.raises(swimrs.InputError, match="cannot write"):
        tr.save(tmp_path / "missing_dir" / "t.npz")


def test_load_errors_name_the_path(tmp_path):
    with pytest.raises(swimrs.InputError, match=r"cannot read trajectory '.*nothing': no such"):
        swimrs.Trajectory.load(tmp_path / "nothing")
    (tmp_path / "text.npz").write_text("not a zip")
    with pytest.raises(swimrs.InputError, match=r"'.*text.npz' is not a readable .npz"):
        swimrs.Trajectory.load(tmp_path / "text.npz")
    with zipfile.ZipFile(tmp_path / "broken.npz", "w") as z:
        for key in ("t", "state", "shape_velocity", "period", "stats"):
            z.writestr(f"{key}.npy", b"\x93NUMPY garbage")
    with pytest.raises(swimrs.InputError, match=r"broken.npz' is not a readable"):
        swimrs.Trajectory.load(tmp_path / "broken.npz")
    np.savez(tmp_path / "other.npz", t=np.zeros(2))
    with pytest.raises(swimrs.InputError, match=r"lacks the entries \['state', 'shape_velocity'"):
        swimrs.Trajectory.load(tmp_path / "other.npz")
    np.save(tmp_path / "single.npy", np.zeros(3))
    with pytest.raises(swimrs.InputError, match="single .npy array"):
        swimrs.Trajectory.load(tmp_path / "single.npy")
    np.savez(
        tmp_path / "bad.npz",
        t=np.zeros(2),
        state=np.zeros((3, 8)),
        shape_velocity=[0],
        period=1.0,
        stats=[0, 0, 0],
    )
    with pytest.raises(swimrs.InputError, match=r"bad.npz' is not a valid trajectory file"):
        swimrs.Trajectory.load(tmp_path / "bad.npz")


def test_simulate_many_failure_has_partial():
    # starts at |c_1| = 0.3 and reaches 1.1: leaves the admissible set |c_1| < 1
    leaves = gaits.Circle((0, 1), 0.4, T, 2, center=(0.7, 0.0), phase=np.pi)
    with pytest.raises(swimrs.IntegrationError) as e:
        SW.simulate_many([G, leaves], T)
    err = e.value
    assert err.index == 1 and "item 1" in str(err)
    part = err.partial
    assert isinstance(part, swimrs.Trajectory) and len(part) >= 1
    assert part.t[-1] <= err.t_reached + 1e-12
    np.testing.assert_allclose(part.shape, leaves(part.t)[0], atol=1e-12)
    with pytest.raises(swimrs.IntegrationError) as one:
        SW.simulate(leaves, T)
    assert one.value.t_reached == pytest.approx(err.t_reached, rel=1e-12)


@pytest.mark.parametrize("bad", [5, [1.0, 2.0, 3.0], np.zeros((2, 2)), "abc"])
def test_simulate_many_impulses_shape(bad):
    with pytest.raises(
        swimrs.InputError,
        match=r"impulses must (be one \(3,\) row per item, "
        r"shape \(k, 3\)|be real numbers)",
    ):
        SW.simulate_many(G, 1.0, impulses=bad)
    with pytest.raises(swimrs.InputError, match="poses"):
        SW.simulate_many(G, 1.0, poses=bad)


def test_simulate_many_impulses_broadcast_the_gait():
    out = SW.simulate_many(G, 1.0, impulses=np.zeros((2, 3)), poses=[(0, 0, 0), (1, 0, 0)])
    assert len(out) == 2
    np.testing.assert_allclose(out[1].pose[:, 0] - out[0].pose[:, 0], 1.0, atol=1e-12)


def test_to_csv_is_atomic_and_names_the_path(tmp_path, monkeypatch):
    tr = SW.simulate(G, 1.0)
    out = tr.to_csv(tmp_path / "a.csv")
    assert out == tmp_path / "a.csv"
    rows = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(rows[:, 0], tr.t)
    (tmp_path / "d").mkdir()
    with pytest.raises(swimrs.InputError, match=r"cannot write '.*d'"):
        tr.to_csv(tmp_path / "d")
    with pytest.raises(swimrs.InputError, match="CSV path must be a str or a path, got NaN"):
        tr.to_csv(np.nan)

    def broken(fh, *a, **k):
        fh.write(b"t,d1\n")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savetxt", broken)
    with pytest.raises(swimrs.InputError, match="cannot write .*No space left"):
        tr.to_csv(tmp_path / "b.csv")
    assert sorted(os.listdir(tmp_path)) == ["a.csv", "d"]


CONFORMAL = swimrs.Swimmer(swimrs.ConformalShape(2), mass=1.3, fluid_density=0.9)


def test_trajectory_save_load_csv(tmp_path):
    tr = CONFORMAL.simulate(gaits.Circle((0, 1), 0.1, T, 4), T, impulse=(0.1, 0, 0))
    tr.save(tmp_path / "a.npz")
    back = swimrs.Trajectory.load(tmp_path / "a.npz")
    np.testing.assert_array_equal(back.state, tr.state)
    assert back.period == tr.period and back.stats == tr.stats
    tr.to_csv(tmp_path / "a.csv")
    data = np.loadtxt(tmp_path / "a.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 1:11], tr.state, rtol=1e-15)
    head = (tmp_path / "a.csv").read_text().splitlines()[0]
    assert head.startswith("t,d1,d2,theta,p1,p2,p3,s1")


#: the closed form: simulate_many refuses what is not a gait for every model
CFM = paper.ClosedFormModel()


@pytest.mark.parametrize("v", BIG)
@pytest.mark.parametrize(
    "call,name,rng",
    [
        (lambda v: SW.simulate(G, 1.0, max_steps=v), "max_steps", "between 1 and 1000000000"),
        (lambda v: SW.simulate_many(G, 1.0, max_steps=v), "max_steps", "between 1 and 1000000000"),
    ],
)
def test_huge_integers_name_the_argument_and_range(call, name, rng, v):
    with pytest.raises(swimrs.InputError) as e:
        call(v)
    assert f"{name}={v} must be {rng}" in str(e.value)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: SW.simulate(G, 1e300), r"t_end=1e\+300 must be finite and in \(0, 1e\+100\]"),
        (lambda: SW.simulate(G, 1.0, step=np.inf), r"step=inf must be finite and in \(0"),
        (lambda: SW.simulate(G, 1.0, rtol=1e-20), r"rtol=1e-20 must be finite and between 1e-16"),
        (lambda: SW.simulate(G, 1.0, rtol=2.0), r"rtol=2.0 must be finite and between 1e-16 and 1"),
        (lambda: SW.simulate(G, 1.0).net_motion(-1.0), r"period=-1.0 must be finite and in \(0"),
    ],
)
def test_reals_out_of_range(call, match):
    with pytest.raises(swimrs.InputError, match=match):
        call()


@pytest.mark.parametrize(
    "call,name",
    [
        (lambda: SW.simulate(G, 1.0, fixed_step="no"), "fixed_step"),
        (lambda: SW.simulate(G, 1.0, phases=1), "phases"),
        (lambda: SW.simulate(G, 1.0, progress="no"), "progress"),
        (lambda: SW.simulate_many(G, 1.0, fixed_step="yes"), "fixed_step"),
    ],
)
def test_options_must_be_bools(call, name):
    with pytest.raises(swimrs.InputError, match=f"{name} must be True(, False or None| or False)"):
        call()


def test_bool_options_accept_bools():
    assert len(SW.simulate(G, 1.0, progress=False, fixed_step=False)) > 1


def test_bad_ensemble_options():
    with pytest.raises(swimrs.InputError, match="ensembles need Rust gaits"):
        SW.simulate_many([lambda t: ([0, 0], [0, 0])], 1.0)
    with pytest.raises(swimrs.InputError, match="one entry per item"):
        SW.simulate_many([G, G], 1.0, impulses=[(0, 0, 0)] * 3)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: swimrs.Trajectory([0.0], np.zeros((1, 8)), np.zeros((1, 2)), stats=5), "stats"),
        (
            lambda: swimrs.Trajectory([0.0], np.zeros((1, 8)), np.zeros((1, 2)), period="x"),
            "period must be a real number",
        ),
        (lambda: SW.simulate_many(np.nan, 1.0), "gaits must be a gait or a list of gaits, got NaN"),
        (lambda: CFM.simulate_many(5, 1.0), "gaits must be a gait or a list of gaits, got 5"),
    ],
)
def test_wrong_types_name_the_argument(call, match):
    with pytest.raises(swimrs.InputError, match=match):
        call()


ABSURD = {
    "simulate_many_huge_default_output": """
        model = paper.ClosedFormModel()
        g = gaits.Circle((0, 1), 0.5, 2 * np.pi, 3)
        model.simulate_many([g, g], 1e9)
    """,
    "simulate_huge_default_output": """
        model = paper.ClosedFormModel()
        model.simulate(gaits.Circle((0, 1), 0.5, 2 * np.pi, 3), 1e9)
    """,
    "simulate_t_end_1e300": """
        model = paper.ClosedFormModel()
        model.simulate(gaits.Circle((0, 1), 0.5, 2 * np.pi, 3), 1e300)
    """,
    "net_motion_tiny_period": """
        model = paper.ClosedFormModel()
        tr = model.simulate(gaits.Circle((0, 1), 0.5, 2 * np.pi, 3), 2 * np.pi)
        tr.net_motion(1e-9)
    """,
}


@pytest.mark.subprocess
@pytest.mark.parametrize("name", absurd_params(ABSURD))
def test_absurd_request_is_refused(name: str) -> None:
    assert_refused(ABSURD[name])


EXTREME_CASES = {
    "simulate max_steps": "SW.simulate(G, 1.0, max_steps=v)",
    "simulate_many max_steps": "SW.simulate_many([G], 1.0, max_steps=v)",
}


@pytest.mark.subprocess
@pytest.mark.parametrize("case", extreme_params(EXTREME_CASES, {"simulate max_steps"}))
def test_extreme_integers(case: str, extreme_sweeps: dict[str, dict[str, str]]) -> None:
    bad = {v: o for v, o in extreme_sweeps[case].items() if o not in ALLOWED}
    assert not bad, f"{case}: {bad}"
    assert len(extreme_sweeps[case]) == len(EXTREME)


@pytest.mark.parametrize("what", ["impulses", "poses"])
def test_ragged_per_item_arguments_are_input_errors(what):
    sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    g = gaits.Circle((0, 1), 0.1, 2 * np.pi, 2)
    ragged = [[0.0, 0.0, 0.0], [0.0, 0.0]]
    with pytest.raises(swimrs.InputError, match=what):
        sw.simulate_many([g, g], 1.0, **{what: ragged})
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as pool, pytest.raises(swimrs.InputError, match=what):
        sw.simulate_many([g, g], 1.0, client=pool, **{what: ragged})


@pytest.mark.parametrize("stats", [[1, 2], [1.5, 2.0, 3.0], [[1, 2, 3]]])
def test_a_foreign_file_with_bad_stats_is_named(tmp_path, stats):
    sw = swimrs.Swimmer(swimrs.ConformalShape(1))
    tr = sw.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0)
    p = tmp_path / "t.npz"
    tr.save(p)
    with np.load(p) as d:
        entries = {k: d[k] for k in d.files}
    entries["stats"] = np.array(stats)
    np.savez(p, **entries)
    with pytest.raises(swimrs.InputError, match="'stats' entry must be 3 integers"):
        swimrs.Trajectory.load(p)
