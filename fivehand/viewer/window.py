"""A meshcat window that needs no server: the scene is kept in this process.

:class:`OfflineWindow` stands in for ``meshcat.visualizer.ViewerWindow``. It
feeds each command to meshcat's own scene-tree bookkeeping
(``ZMQWebSocketBridge.handle_zmq``) instead of a ZeroMQ socket, so
``meshcat.Visualizer(window=OfflineWindow()).static_html()`` gives the very
page ``meshcat-server`` would, with no process, port or network involved.
:func:`serve` later hands the recorded tree to a real bridge bound to one host.
"""

from __future__ import annotations

import contextlib
import io
import ipaddress
import socket
import sys
from typing import TYPE_CHECKING, Any, TextIO

import meshcat
import umsgpack
from meshcat.servers.tree import SceneTree, find_node
from meshcat.servers.zmqserver import ZMQWebSocketBridge

from .._util.errors import FivehandError, brief

if TYPE_CHECKING:
    import tornado.web


class ServerError(FivehandError):
    """The meshcat server could not start (e.g. its port is in use)."""


class OfflineWindow:
    """In-process replacement for meshcat's ``ViewerWindow`` (no sockets).

    Attributes:
        tree: meshcat's ``SceneTree`` of every object, transform and property sent.
    """

    web_url = None
    server_proc = None

    def __init__(self) -> None:
        self.tree = SceneTree()
        self.websocket_pool: set = set()
        self._reply = b""

    # The bridge calls self.zmq_socket.send(reply) and forwards to websockets.
    @property
    def zmq_socket(self) -> OfflineWindow:
        """The window itself: the bridge's replies come back to :meth:`send`."""
        return self

    def forward_to_websockets(self, frames: list[bytes]) -> None:
        """Do nothing: an offline window has no browser to forward to."""

    def _handle(self, frames: list[bytes]) -> bytes:
        self._reply = b""
        ZMQWebSocketBridge.handle_zmq(self, frames)  # duck-typed self
        return self._reply

    def send(self, command: Any) -> None:
        """Apply one meshcat command (``SetObject``, ``SetTransform``, ...).

        ``command`` is any of meshcat's command classes (they share no base), or the
        bridge's reply (bytes).
        """
        if isinstance(command, bytes):  # the bridge's reply
            self._reply = command
            return
        data = command.lower()
        reply = self._handle([data["type"].encode("utf-8"), data["path"].encode("utf-8"), umsgpack.packb(data)])
        if reply != b"ok":
            raise FivehandError(f"meshcat rejected {data['type']} {data['path']}: {reply!r}")
        if data["type"] == "set_property":
            self._keep_last_property(data)

    def _keep_last_property(self, data: dict) -> None:
        """Drop a node's earlier values of the property just set: the page replays only the last."""
        node = find_node(self.tree, [p for p in data["path"].split("/") if p])
        latest = node.properties[-1]
        node.properties = [
            packed for packed in node.properties[:-1] if umsgpack.unpackb(packed).get("property") != data["property"]
        ] + [latest]

    def get_scene(self) -> str:
        """The self-contained HTML page of the scene (meshcat's ``static_html``)."""
        return self._handle([b"get_scene"]).decode("utf-8")

    def close(self) -> None:
        """Nothing to release (meshcat's ``Visualizer.close`` calls this)."""


def offline_visualizer() -> meshcat.Visualizer:
    """A ``meshcat.Visualizer`` recording into an :class:`OfflineWindow`."""
    return meshcat.Visualizer(window=OfflineWindow())


class _HostBridge(ZMQWebSocketBridge):
    """meshcat's bridge with its web server bound to ``host`` only.

    meshcat binds ZeroMQ to ``host`` but calls ``app.listen(port)``, which
    listens on every interface; this passes ``address=host`` through.
    """

    def make_app(self) -> tornado.web.Application:
        app = super().make_app()
        listen = app.listen
        app.listen = lambda port, **kw: listen(port, address=self.host, **kw)
        return app


def is_loopback(host: str) -> bool:
    """True when every address ``host`` names is a loopback one (127.0.0.0/8, ::1): the scene stays on this machine."""
    try:
        infos = socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)
    except (OSError, UnicodeError, ValueError):
        return False
    return bool(infos) and all(ipaddress.ip_address(str(info[4][0]).split("%")[0]).is_loopback for info in infos)


def check_host(host: str) -> None:
    """Refuse a ``host`` that is not an address (or name of an address) of this machine, before serving.

    Raises:
        ServerError: ``host`` does not resolve, or no interface of this machine has its address.
    """
    if not isinstance(host, str) or not host or any(ord(c) < 33 or ord(c) == 127 for c in host):
        raise ServerError(
            f"--host {brief(host)} is not a host: give an address of this machine, e.g. 127.0.0.1 "
            "(this machine only) or 0.0.0.0 (every interface)"
        )
    try:
        family, kind, proto, _, address = socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)[0]
    except (OSError, UnicodeError, ValueError) as exc:
        raise ServerError(
            f"--host {brief(host)} is not a known host ({getattr(exc, 'strerror', None) or exc}): "
            "give an address of this machine, e.g. 127.0.0.1"
        ) from None
    with socket.socket(family, kind, proto) as probe:
        try:
            probe.bind((address[0], 0))
        except OSError as exc:
            raise ServerError(
                f"--host {brief(host)} is not an address of this machine ({exc.strerror}): give one "
                "of its addresses, e.g. 127.0.0.1 or 0.0.0.0"
            ) from None


def start_bridge(tree: SceneTree, host: str = "127.0.0.1", port: int | None = None) -> ZMQWebSocketBridge:
    """A meshcat web server for ``tree`` bound to ``host``; not yet running.

    Args:
        tree: The scene to serve (``OfflineWindow.tree``).
        host: Interface to bind; the default keeps it on this machine.
        port: Web port; ``None`` takes the first free one from 7000.

    Raises:
        ServerError: ``port`` is in use or ``host`` cannot be bound.
    """
    check_host(host)
    try:
        with contextlib.redirect_stderr(io.StringIO()):  # meshcat's "Port in use" chatter
            bridge = _HostBridge(host=host, port=port)
    except OSError as exc:
        raise ServerError(f"cannot serve on {host}:{port}: {exc.strerror or exc}") from None
    except Exception as exc:  # zmq.ZMQError for a bad host, meshcat's "no port"
        raise ServerError(f"cannot serve on {host}:{port}: {exc}") from None
    bridge.tree = tree
    return bridge


def serve(window: OfflineWindow, host: str = "127.0.0.1", port: int | None = None, out: TextIO = sys.stdout) -> None:
    """Serve the recorded scene until Ctrl-C (blocks); prints the URL to ``out``."""
    bridge = start_bridge(window.tree, host, port)
    print(f"open {bridge.web_url} in a browser (Ctrl-C to stop)", file=out, flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    finally:
        bridge.zmq_socket.close(linger=0)
