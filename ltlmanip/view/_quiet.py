"""Start and stop viser servers without their console banners on our stdout."""

from __future__ import annotations

import contextlib
import io

import viser

from ltlmanip.errors import InputError


def start_server(host: str, port: int | None) -> viser.ViserServer:
    """A viser server on ``host``:``port`` (free port if None); error if ``port`` is taken."""
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host=host, port=port or 0, verbose=False)
    if port and server.get_port() != port:
        stop_server(server)
        raise InputError(f"port {port} on {host} is in use; choose another with --port")
    return server


def stop_server(server: viser.ViserServer) -> None:
    with contextlib.redirect_stdout(io.StringIO()):
        server.stop()
