"""The interactive designer's web server (Starlette on uvicorn), started by ``chacra serve``.

It moves bytes only: every document is checked and answered by
:mod:`chacra.app.designer`, with the command line's readers underneath.
"""

from chacra.server.app import STATIC, Initial, create_app

__all__ = ["create_app", "Initial", "STATIC"]
