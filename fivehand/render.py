"""Render the xacro template into URDF text, deterministically and cached.

The cache key is a SHA-256 of the template files, the xacro arguments and the
xacro version, so a change to any of them renders afresh. Cache files are
written atomically (temporary file, then ``os.replace``): concurrent renders
never see a partial file. The cache lives in ``$FIVEHAND_CACHE_DIR``, else
``$XDG_CACHE_HOME/fivehand``, else ``~/.cache/fivehand``; when it cannot be
written, rendering still succeeds without it.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import importlib.resources
import os
import tempfile
import threading
from pathlib import Path

from .errors import RenderError
from .hand_data import TEMPLATE_NAME, template_files
from .parameters import HandParameters

_XACRO_LOCK = threading.Lock()  # xacro keeps module-global state while it runs
_TEMPLATE_SOURCES = (TEMPLATE_NAME, "macros.xacro", "hand_data.yaml")


def cache_dir() -> Path:
    """The folder where rendered URDFs are cached."""
    env = os.environ.get("FIVEHAND_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "fivehand"


def cache_key(params: HandParameters) -> str:
    """Hex SHA-256 of the template sources, the xacro arguments and xacro's version."""
    h = hashlib.sha256()
    files = template_files()
    for name in _TEMPLATE_SOURCES:
        h.update(name.encode())
        h.update((files / name).read_bytes())
    for key, value in sorted(params.xacro_args().items()):
        h.update(f"{key}={value};".encode())
    h.update(_xacro_version().encode())
    return h.hexdigest()


def render_urdf(params: HandParameters, *, use_cache: bool = True) -> str:
    """URDF text of the hand described by ``params``.

    Raises:
        RenderError: xacro failed on the template (a packaging problem).
    """
    key = cache_key(params)
    path = cache_dir() / f"fivehand-{key[:32]}.urdf"
    if use_cache:
        try:
            return path.read_text(encoding="utf-8")
        except OSError:
            pass
    text = _render(params)
    if use_cache:
        _write_atomic(path, text)
    return text


def urdf_string(
    hl: float = 0.19,
    hb: float = 0.09,
    side: str = "right",
    proportions: str = "paper",
    radius_scale: float = 1.0,
    density: float = 1100.0,
) -> str:
    """URDF text of the hand with hand length ``hl`` and breadth ``hb`` [m].

    Validates its arguments (see :class:`~fivehand.HandParameters`).
    """
    return render_urdf(HandParameters(hl, hb, side, proportions, radius_scale, density))


def _render(params: HandParameters) -> str:
    import xacro

    with importlib.resources.as_file(template_files()) as folder:
        template = os.path.join(folder, TEMPLATE_NAME)
        with _XACRO_LOCK:
            try:
                doc = xacro.process_file(template, mappings=params.xacro_args())
            except Exception as exc:  # xacro raises bare Exceptions of its own
                raise RenderError(f"xacro could not render {template}: {exc}") from exc
    return doc.toprettyxml(indent="  ")


def _write_atomic(path: Path, text: str) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".fivehand-", suffix=".tmp", dir=path.parent)
    except OSError:
        return  # no writable cache: render without it
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except OSError:
        try:
            os.unlink(tmp)
        except OSError:
            pass


def _xacro_version() -> str:
    try:
        return importlib.metadata.version("xacro")
    except importlib.metadata.PackageNotFoundError:  # pragma: no cover
        return "unknown"
