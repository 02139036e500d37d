"""PDDL export of the task-planning problem, so any classical planner can solve it.

:func:`export_pddl` builds the domain and problem text (of one DFA, or of the
conjuncts' DFAs :func:`spec_automata` gives); :func:`write_pddl`
writes them to a directory; :func:`parse_plan_cost` reads the cost a
Fast Downward plan file reports.
"""

from ltlmanip.pddl._automaton import spec_automata
from ltlmanip.pddl._export import PddlTask, export_pddl
from ltlmanip.pddl._files import parse_plan_cost, write_pddl

__all__ = ["PddlTask", "export_pddl", "parse_plan_cost", "spec_automata", "write_pddl"]
