"""``chacra serve``: the interactive designer in the browser."""

from __future__ import annotations

import argparse
import errno
import signal
import socket
import sys
import threading
import time
import webbrowser
from pathlib import Path

from chacra.cli.values import whole
from chacra.errors import FormatError

__all__ = ["add_parser", "run", "serve", "DEFAULT_PORT", "DEFAULT_PROJECTS"]

DEFAULT_PORT = 8765
DEFAULT_PROJECTS = "chacra-projects"
#: How many ports after the default are tried when it is taken (only when no --port is given).
_PORT_TRIES = 20


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add the ``serve`` sub-command to the command line's sub-parsers."""
    serve_parser = commands.add_parser("serve", help="start the interactive designer in the browser")
    serve_parser.add_argument("file", nargs="?", metavar="FILE",
                              help="a .chacra.json file to open (default: a built-in example)")
    serve_parser.add_argument("--port", type=whole, default=None,
                              help=f"port to listen on (default {DEFAULT_PORT}, or the next free one)")
    serve_parser.add_argument("--host", default="127.0.0.1",
                              help="address to listen on (default 127.0.0.1: only this computer)")
    serve_parser.add_argument("--no-browser", action="store_true", help="do not open the browser")
    serve_parser.add_argument("--projects", metavar="DIR",
                              help=f"projects folder, where the designer saves (default: FILE's folder, "
                                   f"else ./{DEFAULT_PROJECTS})")


def run(arguments: argparse.Namespace) -> int:
    """Run ``chacra serve``; returns the exit code."""
    return serve(arguments.file, host=arguments.host, port=arguments.port, open_browser=not arguments.no_browser,
                 projects=arguments.projects)


def _loopback(host: str) -> bool:
    return host in ("127.0.0.1", "localhost", "::1") or host.startswith("127.")


def _bind(host: str, port: int | None) -> socket.socket:
    """A listening socket on ``host``: ``port``, or the default port or one of the next free ones."""
    if port is not None and not 0 <= port <= 65535:
        raise FormatError("--port", "", f"expected a port from 0 to 65535, got {port}")
    candidates = [port] if port is not None else [DEFAULT_PORT + offset for offset in range(_PORT_TRIES)]
    try:
        infos = socket.getaddrinfo(host, None, type=socket.SOCK_STREAM)
    except socket.gaierror:
        raise FormatError("--host", "", f"unknown address '{host}'") from None
    family = infos[0][0]
    last: OSError | None = None
    for candidate in candidates:
        sock = socket.socket(family, socket.SOCK_STREAM)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            sock.bind((host, candidate))
            sock.set_inheritable(True)
            return sock
        except OSError as error:
            sock.close()
            last = error
            if error.errno not in (errno.EADDRINUSE, errno.EACCES):
                raise FormatError("--host", "", f"cannot listen on {host} ({error.strerror or error})") from None
    if port is not None:
        raise FormatError("--port", "", f"port {port} is already in use; choose another with --port")
    raise FormatError("--port", "", f"ports {candidates[0]} to {candidates[-1]} are all in use ({last}); "
                                    "choose one with --port")


def _interrupt(signum, frame) -> None:
    raise KeyboardInterrupt


def _stop_on_sigterm():
    """Make SIGTERM (``kill PID``) stop the designer as Ctrl+C does: the worker processes shut down, no leak.

    The server answers SIGTERM by shutting down, then raises it again: this handler turns it into the
    KeyboardInterrupt that Ctrl+C gives. Returns the handler it replaced (None off the main thread).
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    return signal.signal(signal.SIGTERM, _interrupt)


def _open_when_ready(server, url: str) -> None:
    deadline = time.monotonic() + 15
    while not server.started and time.monotonic() < deadline and not server.should_exit:
        time.sleep(0.05)
    if server.started:
        try:
            webbrowser.open(url)
        except Exception:  # no browser here: the printed address is enough
            pass


def serve(file: str | Path | None = None, *, host: str = "127.0.0.1", port: int | None = None,
          open_browser: bool = True, projects: str | Path | None = None, example: str = "excavator") -> int:
    """Start the designer on ``file`` (or a built-in example) and serve until interrupted.

    The file is read and checked first, as every command reads its input:
    an invalid file stops here with a one-line error (a :class:`FormatError`).
    """
    import uvicorn

    from chacra.app.designer import open_file
    from chacra.formats import read_bytes
    from chacra.server import Initial, create_app
    from chacra.server.limits import MAX_WS_MESSAGE_BYTES
    from chacra.server.projects import ProjectStore
    from chacra.server.security import LOOPBACK_HOSTS
    from chacra.server.timeouts import uvicorn_options
    from chacra.server.websocket import start_workers, stop_workers

    initial = Initial(example=example)
    if file is not None:
        path = Path(file)
        view = open_file(read_bytes(path), str(file))
        folder = Path(projects) if projects is not None else path.resolve().parent
        name = ProjectStore(folder).name_of(path)
        initial = Initial(example=example, project=name, view=None if name else view)
    else:
        folder = Path(projects) if projects is not None else Path(DEFAULT_PROJECTS)
    if folder.exists() and not folder.is_dir():
        raise FormatError(str(folder), "", "the projects folder is a file, not a folder")
    hosts = LOOPBACK_HOSTS if _loopback(host) else None
    if hosts is not None and host not in hosts:
        hosts = (*hosts, host)
    app = create_app(folder, initial=initial, hosts=hosts)
    sock = _bind(host, port)
    bound_port = sock.getsockname()[1]
    shown = f"[{host}]" if ":" in host else host
    url = f"http://{shown}:{bound_port}/"
    config = uvicorn.Config(app, **uvicorn_options(MAX_WS_MESSAGE_BYTES + 1024))
    server = uvicorn.Server(config)
    start_workers()  # the live checks' worker processes start while the browser opens
    print(f"chacra designer: {url}  (projects in {folder.resolve()}; press Ctrl+C to stop)", flush=True)
    if hosts is None:
        print("warning: listening on a public address: anyone on your network can open the designer",
              file=sys.stderr, flush=True)
    if open_browser:
        threading.Thread(target=_open_when_ready, args=(server, url), daemon=True).start()
    previous = _stop_on_sigterm()
    try:
        server.run(sockets=[sock])
    except KeyboardInterrupt:  # Ctrl+C (or kill: SIGTERM) is how the designer is stopped: not an error
        pass
    finally:
        sock.close()
        stop_workers()
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
    print("chacra designer stopped", flush=True)
    return 0
