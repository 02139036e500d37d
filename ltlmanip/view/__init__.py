"""The viser web view of scenes and plans: the only package that imports viser.

- :func:`serve` starts a live view (returns a :class:`ViewServer` with ``url``/``stop()``).
- :func:`write_html` writes a self-contained page that plays the plan with no server.
- :func:`show_plan` is what ``ltlmanip plan --view/--html`` calls.
"""

from ltlmanip.view._record import record_html, write_html
from ltlmanip.view._server import ViewServer, serve
from ltlmanip.view._show import show_plan
from ltlmanip.view._timeline import Moment, Timeline

__all__ = [
    "Moment",
    "Timeline",
    "ViewServer",
    "record_html",
    "serve",
    "show_plan",
    "write_html",
]
