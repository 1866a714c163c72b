"""Every fivehand error survives pickling, so an error raised in a worker process of a pool
(``concurrent.futures``, ``multiprocessing``, Dask) reaches the parent as itself, not as a
``BrokenProcessPool`` from an unpicklable exception."""

from __future__ import annotations

import importlib
import inspect
import pickle
import pkgutil
from concurrent.futures import ProcessPoolExecutor

import pytest

import fivehand
from fivehand._util.errors import FivehandError, InvalidParameter


def _all_subclasses(cls: type) -> list[type]:
    out = []
    for sub in cls.__subclasses__():
        out += [sub, *_all_subclasses(sub)]
    return out


def _error_classes() -> list[type]:
    for info in pkgutil.walk_packages(fivehand.__path__, "fivehand."):
        if info.name.endswith("__main__"):  # runs the command line
            continue
        try:
            importlib.import_module(info.name)
        except ImportError:  # an optional extra (MuJoCo, Dask) that is not installed
            continue
    return sorted(set(_all_subclasses(FivehandError)) | {FivehandError}, key=lambda c: c.__qualname__)


def _instance(cls: type) -> FivehandError:
    """An instance built with plain arguments: strings, else numbers, for every required parameter."""
    params = [
        p
        for p in inspect.signature(cls.__init__).parameters.values()
        if p.name != "self" and p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
    ]
    for fill in ("why", 0.25):
        try:
            return cls(*[fill] * len(params))
        except (TypeError, ValueError):
            continue
    raise AssertionError(f"could not build a {cls.__qualname__} from plain arguments")


def _raise_invalid(mu: float) -> None:
    raise InvalidParameter("mu", mu, "[0, 10]")


ERRORS = _error_classes()


def test_the_package_defines_the_errors_this_test_walks():
    names = {c.__name__ for c in ERRORS}
    assert {
        "InvalidParameter",
        "UnknownName",
        "NotWithinJointLimits",
        "DocumentError",
        "JobFileError",
        "OutputError",
        "MissingDependency",
    } <= names


@pytest.mark.parametrize("cls", ERRORS, ids=lambda c: c.__qualname__)
def test_every_error_pickles_to_an_equal_error(cls):
    exc = _instance(cls)
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is cls
    assert str(back) == str(exc)
    assert back.args == exc.args
    assert vars(back) == vars(exc)


def test_an_error_raised_in_a_worker_process_reaches_the_parent_as_itself():
    with ProcessPoolExecutor(1) as pool:
        with pytest.raises(InvalidParameter) as info:
            pool.submit(_raise_invalid, 42.0).result()
    assert (info.value.name, info.value.value, info.value.allowed) == ("mu", 42.0, "[0, 10]")
