"""ltlmanip: manipulation planning for tasks written in co-safe LTL.

The core (``ltl``, ``automaton``, ``scene``, ``abstraction``, ``planning``,
``synergy``) is pure Python over plain data; the adapters (``robot``,
``collision``, ``motion``, ``view``) wrap yourdfpy, FCL, OMPL and viser.
"""

__version__ = "0.1.0"
