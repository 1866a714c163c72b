"""Screenshots of HTML pages with headless Chromium (Debian's ``chromium``).

WebGL renders without a GPU through SwiftShader (``--use-angle=swiftshader
--enable-unsafe-swiftshader``). The browser runs with a throw-away profile,
no background networking and every host name unresolvable, so a page that
needed the network would render blank; it is killed, with all its children,
if it overruns ``timeout``.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import tempfile
from pathlib import Path

from .._util.errors import FivehandError

#: Where Debian installs it; ``FIVEHAND_CHROMIUM`` overrides.
CHROMIUM = "/usr/bin/chromium"

FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--host-resolver-rules=MAP * ~NOTFOUND",
    "--hide-scrollbars",
)


class BrowserError(FivehandError):
    """Chromium is missing, failed, or wrote no screenshot."""


def chromium_path() -> str | None:
    """The Chromium executable, or None when it is not installed."""
    path = os.environ.get("FIVEHAND_CHROMIUM", CHROMIUM)
    return path if os.access(path, os.X_OK) else None


def screenshot(
    page: str | os.PathLike,
    png: str | os.PathLike,
    size: tuple[int, int] = (800, 600),
    budget_ms: int = 3000,
    timeout: float = 60.0,
) -> Path:
    """Render the local HTML file ``page`` and save a ``size`` [px] PNG to ``png``.

    ``budget_ms`` is Chromium's virtual-time budget: how long the page may run
    (animation frames, scripts) before the picture is taken.
    """
    exe = chromium_path()
    if exe is None:
        raise BrowserError(f"chromium not found at {CHROMIUM} (apt-get install chromium)")
    page, png = Path(page).resolve(), Path(png).resolve()
    if png.exists():
        png.unlink()
    profile = tempfile.mkdtemp(prefix="fivehand-chromium-")
    args = [
        exe,
        *FLAGS,
        f"--user-data-dir={profile}",
        f"--screenshot={png}",
        f"--window-size={size[0]},{size[1]}",
        f"--virtual-time-budget={int(budget_ms)}",
        page.as_uri(),
    ]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        raise BrowserError(f"chromium took more than {timeout:g} s on {page}") from None
    finally:
        try:  # its helper processes share its session: end any that linger
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()
        shutil.rmtree(profile, ignore_errors=True)
    if not png.is_file():
        tail = err.decode(errors="replace").strip().splitlines()[-3:] if err else []
        raise BrowserError(f"chromium wrote no screenshot of {page} (exit {proc.returncode}): {' | '.join(tail)}")
    return png
