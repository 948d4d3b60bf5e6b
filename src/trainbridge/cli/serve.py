"""``trainbridge serve [--port 8050] [--host 127.0.0.1] [--open]``: the local web app.

Listens on loopback unless ``--host`` says otherwise, prints its URL on stdout once
the socket is bound, and serves until interrupted (Ctrl-C or SIGTERM: it stops within
seconds, cancelling running jobs). ``--port 0`` picks a
free port. Finished runs are kept in ``web.sqlite`` in the user's data folder
(``$TRAINBRIDGE_DATA_DIR``, else ``$XDG_DATA_HOME/trainbridge``).
"""

from __future__ import annotations

import sys


def add_arguments(parser) -> None:
    parser.add_argument("--port", type=int, default=8050, help="TCP port (default 8050; 0: any free port)")
    parser.add_argument("--host", default="127.0.0.1",
                        help="address to listen on (default 127.0.0.1: this machine only)")
    parser.add_argument("--open", action="store_true", help="open the page in the web browser")


def execute(args) -> int:
    import ipaddress
    import os
    import socket

    from ..errors import InputError

    if not 0 <= args.port <= 65535:
        raise InputError("--port", f"must be 0 to 65535, got {args.port}")
    try:
        import uvicorn

        from ..web.server import LOOPBACK, create_app
    except ImportError as exc:
        raise InputError("serve", f"the web app needs {exc.name} (pip install trainbridge)") from None
    try:
        loopback = args.host in LOOPBACK or ipaddress.ip_address(args.host).is_loopback
    except ValueError:
        loopback = False
    family = socket.AF_INET6 if ":" in args.host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((args.host, args.port))
    except OSError as exc:
        sock.close()
        raise InputError("--port", f"cannot listen on {args.host}:{args.port}: {exc.strerror or exc}") from None
    sock.listen(128)
    # check reports draw their figures in worker threads: never a window backend
    os.environ.setdefault("MPLBACKEND", "Agg")
    port = sock.getsockname()[1]
    app = create_app(loopback_only=loopback)
    name = f"[{args.host}]" if family == socket.AF_INET6 else args.host
    url = f"http://{name}:{port}/"
    print(url, flush=True)
    if not loopback:
        print("trainbridge: note: listening beyond this machine: anyone who reaches "
              f"{args.host}:{port} can run cases here", file=sys.stderr)
    if args.open:
        import webbrowser

        webbrowser.open(url)
    config = uvicorn.Config(app, log_level="warning", lifespan="off", access_log=False,
                            timeout_graceful_shutdown=STOP_SECONDS)
    server = uvicorn.Server(config)
    try:
        server.run(sockets=[sock])  # returns on SIGINT or SIGTERM
    finally:
        app.state.runner.shutdown()
        sock.close()
    _exit_now_if_work_remains()
    return 0


STOP_SECONDS = 2
"""On SIGTERM or Ctrl-C, open requests get this long [s] before the server closes them."""


def _exit_now_if_work_remains() -> None:
    """Leave at once if worker threads still compute (a passage checks for cancel only
    between passages; the interpreter would wait for it). Finished runs are already
    committed to the store."""
    import os
    import threading

    busy = [t for t in threading.enumerate() if t is not threading.main_thread() and t.is_alive()
            and not t.daemon]
    if busy:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(0)
