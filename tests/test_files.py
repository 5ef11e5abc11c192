"""Result files (``swimrs._files``): atomic writes that follow symbolic links, keep the umask's
permissions, refuse non-regular targets and bad paths with swimrs errors, and JSON that is
JSON."""

from __future__ import annotations

import json
import os
import stat

import numpy as np
import pytest

import swimrs
from swimrs import _files, gaits

SW = swimrs.Swimmer(swimrs.ConformalShape(1))


@pytest.fixture(scope="module")
def traj() -> swimrs.Trajectory:
    return SW.simulate(gaits.Circle((0, 1), 0.1, 2 * np.pi, 2), 1.0)


def test_a_symlink_is_written_through(tmp_path, traj):
    real = tmp_path / "real.npz"
    real.write_bytes(b"old")
    link = tmp_path / "link.npz"
    link.symlink_to(real)
    traj.save(link)
    assert link.is_symlink() and os.readlink(link) == str(real)
    back = swimrs.Trajectory.load(real)
    np.testing.assert_array_equal(back.pose, traj.pose)


@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_new_files_follow_the_umask(tmp_path, traj, mask):
    old = os.umask(mask)
    try:
        p = tmp_path / f"t{mask:o}.npz"
        traj.save(p)
        plain = tmp_path / f"plain{mask:o}"
        plain.write_bytes(b"")
    finally:
        os.umask(old)
    assert stat.S_IMODE(p.stat().st_mode) == stat.S_IMODE(plain.stat().st_mode)
    assert stat.S_IMODE(p.stat().st_mode) == 0o666 & ~mask


def test_a_replaced_file_keeps_its_mode(tmp_path, traj):
    p = tmp_path / "kept.npz"
    p.write_bytes(b"")
    p.chmod(0o640)
    traj.save(p)
    assert stat.S_IMODE(p.stat().st_mode) == 0o640


def test_non_regular_targets_are_refused(tmp_path, traj):
    d = tmp_path / "adir.npz"
    d.mkdir()
    with pytest.raises(swimrs.InputError, match="is a directory"):
        traj.save(d)
    fifo = tmp_path / "pipe.npz"
    os.mkfifo(fifo)
    with pytest.raises(swimrs.InputError, match="not a regular file"):
        traj.save(fifo)


@pytest.mark.parametrize("bad", ["", ".", "/", "a\0b", "dir/"])
def test_bad_paths_are_refused(bad, traj):
    with pytest.raises(swimrs.InputError, match="path"):
        traj.save(bad)


def test_json_has_no_nan(tmp_path):
    p = tmp_path / "x.json"
    _files.write_json(p, {"a": float("nan"), "b": [1.0, float("inf")], "c": {"d": -float("inf")}})
    assert json.loads(p.read_text()) == {"a": None, "b": [1.0, None], "c": {"d": None}}
    assert "NaN" not in p.read_text() and "Infinity" not in p.read_text()
