"""Progress bars (swimrs._progress): where they show (a terminal, a Jupyter kernel, its
detection monkeypatched) and which tqdm bar (the notebook widget with ipywidgets, the text bar
without, never tqdm.auto's "IProgress not found" warning)."""

from __future__ import annotations

import sys
import types
import warnings

import pytest

from swimrs import _progress, control, paper


@pytest.fixture(scope="module")
def cf() -> paper.ClosedFormModel:
    return paper.ClosedFormModel()


class _Shell:
    def __init__(self, kernel: object) -> None:
        self.kernel = kernel


def _fake_ipython(monkeypatch, kernel: object) -> None:
    mod = types.ModuleType("IPython")
    mod.get_ipython = lambda: _Shell(kernel)  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "IPython", mod)


def test_notebook_detection(monkeypatch):
    monkeypatch.delitem(sys.modules, "IPython", raising=False)
    assert not _progress.in_notebook()
    _fake_ipython(monkeypatch, None)  # terminal IPython: a shell without a kernel
    assert not _progress.in_notebook()
    _fake_ipython(monkeypatch, object())
    assert _progress.in_notebook() and _progress.interactive()


def test_bar_class_in_a_kernel(monkeypatch):
    from tqdm.notebook import tqdm as notebook_bar
    from tqdm.std import tqdm as text_bar

    monkeypatch.setattr(_progress, "in_notebook", lambda: True)
    monkeypatch.setattr(_progress, "has_widgets", lambda: True)
    assert _progress.bar_class() is notebook_bar
    monkeypatch.setattr(_progress, "has_widgets", lambda: False)
    assert _progress.bar_class() is text_bar
    monkeypatch.setattr(_progress, "in_notebook", lambda: False)
    monkeypatch.setattr(_progress, "has_widgets", lambda: True)
    assert _progress.bar_class() is text_bar


def test_a_kernel_without_ipywidgets_gets_a_text_bar_and_no_warning(cf, monkeypatch, capsys):
    monkeypatch.setattr(_progress, "in_notebook", lambda: True)
    monkeypatch.setattr(_progress, "has_widgets", lambda: False)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # TqdmWarning: IProgress not found
        control.rank_scan(cf, 50, low=[-1] * 6, high=[1] * 6, depth=1, progress=True)
        bar, update = _progress.progress_bar(10, None, True, "work", "item")
    assert bar is not None and update is not None  # progress=None shows in a kernel
    update(10, 10)
    bar.close()
    err = capsys.readouterr().err
    assert "rank scan" in err and "work: 100%" in err


def test_progress_none_stays_quiet_off_a_terminal(monkeypatch):
    monkeypatch.setattr(_progress, "in_notebook", lambda: False)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: False, raising=False)
    assert _progress.progress_bar(10, None, True, "work", "item") == (None, None)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    bar, _ = _progress.progress_bar(10, None, True, "work", "item")
    assert bar is not None
    bar.close()
    assert _progress.progress_bar(10, None, False, "work", "item") == (None, None)
