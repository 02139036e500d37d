"""Write a (scene, spec) task-planning problem as a PDDL domain and problem with action costs.

One PDDL action per abstraction transition, costing its initial weight (1
per move or hold step, 0 for grasps and places), so an optimal PDDL plan
costs what an optimal guide costs. The DFA is compiled into the domain:
0-ary predicates ``(aut-sN)`` hold the automaton state, and zero-cost
``read-sN-K`` actions step it: one per cube K of state N's guards, testing
the cube's literals through ``(lab ?obj ?label)`` facts kept by grasps and
places (so the export is linear in the DFA's cubes, never in the letters).
World actions need ``(ready)``; those that may change the DFA state delete
it and add ``(sync)``, after which only a read action applies. When the DFA
is stutter-invariant (reading a letter twice equals reading it once: true
of every spec without ``X``) only grasps and places change the letter and
need a read; otherwise every action does. Reads into states that can never
accept are left out, and ``accept-sN`` actions reach the goal ``(done)``.
See ``docs/search.md`` and :mod:`._automaton`.

A spec that is a conjunction can be exported as the product of its conjuncts' minimal
DFAs (:func:`~ltlmanip.pddl._automaton.spec_automata`), each a *component* with states
``(aut-cI-sN)``, read in turn: a world action that may change the letter adds
``(sync-c0)``, a ``read-cI-sN-K`` of component I turns ``(sync-cI)`` into the next
component's, the last one's into ``(ready)``; ``accept`` needs every component in its
accepting state. The fixed order gives a planner one sequence of reads per letter, not
the n! orders of n independent ones (with those, Fast Downward's lazy greedy FF search
took 7.7 s at 6 conjuncts against 3.7 s on the minimal DFA, and more than 30 s at 8;
in turn 0.8 s and 2.4 s, docs/search.md).
The accepting state of a co-safe formula's minimal DFA is a sink (a good prefix stays
good), so the product accepts exactly when the conjunction's DFA does. The export is then
linear in the conjuncts' cubes, never in the product: ``F o1@b1 & … & F o30@b30``, whose
minimal DFA has 2^30 states, is 30 components of two states.
"""

from __future__ import annotations

from dataclasses import dataclass

from ltlmanip.pddl._automaton import DfaTable, dfa_table
from ltlmanip.pddl._names import Names
from ltlmanip.scene import Scene


@dataclass(frozen=True)
class PddlTask:
    """The two PDDL files of one export."""

    domain: str
    """Text of ``domain.pddl``."""
    problem: str
    """Text of ``problem.pddl``."""
    stutter_invariant: bool
    """Whether the DFA is read only after letter changes (grasps and places)."""


def export_pddl(scene: Scene, dfa, *, abstraction: str = "manip") -> PddlTask:
    """The task-planning problem of ``scene`` and ``dfa`` under ``abstraction`` (manip, naive).

    ``dfa`` is the spec's minimal DFA, or a sequence of minimal DFAs whose conjunction
    is the spec (:func:`~ltlmanip.pddl._automaton.spec_automata`), exported as components.
    """
    from ltlmanip.abstraction import ABSTRACTIONS
    from ltlmanip.errors import UnknownNameError

    if abstraction not in ABSTRACTIONS:
        raise UnknownNameError("abstraction", abstraction, ABSTRACTIONS)
    dfas = tuple(dfa) if isinstance(dfa, (tuple, list)) else (dfa,)
    if not dfas:
        raise ValueError("export_pddl needs at least one DFA")
    tables = tuple(dfa_table(scene, d) for d in dfas)
    return _Writer(scene, dfas, tables, abstraction).task()


class _Writer:
    def __init__(self, scene: Scene, dfas, tables: tuple[DfaTable, ...], abstraction: str):
        self.scene, self.tables, self.manip = scene, tables, abstraction == "manip"
        self.props = [[p.partition("@")[::2] for p in d.propositions] for d in dfas]
        self.single = len(tables) == 1
        """One DFA: the original layout (``(aut-sN)``, ``(sync)``), else components."""
        self.accepting = [_sink(t, i) for i, t in enumerate(tables)] if not self.single else []
        self.names = n = Names()
        self.objs = [n.get("obj", o.name) for o in scene.objects]
        self.locs = [n.get("node", loc.name) for loc in scene.locations]
        names = [loc.name for loc in scene.locations]
        if self.manip:
            areas = list(scene.graph.areas)
        else:
            areas = [] if scene.start_area in names else [scene.start_area]
        self.areas = [n.get("node", a) for a in areas]
        self.labels = [n.get("label", lab) for lab in sorted(scene.labels)]
        self.sync_moves = not all(t.stutter_invariant for t in tables)
        self.name = n.get("task", scene.name)

    def _state(self, c: int, s: int) -> str:
        """The predicate of state index ``s`` of component ``c``."""
        return f"(aut-s{s})" if self.single else f"(aut-c{c}-s{s})"

    def _syncs(self) -> list[str]:
        """The facts that say which DFA reads next: the one, or one per component."""
        return ["(sync)"] if self.single else [f"(sync-c{c})" for c in range(len(self.tables))]

    def task(self) -> PddlTask:
        return PddlTask(self.domain(), self.problem(), not self.sync_moves)

    # -- domain -------------------------------------------------------------

    def domain(self) -> str:
        n = self.names
        consts = [
            f"    {' '.join(self.objs)} - obj",
            f"    {' '.join(self.locs + self.areas)} - node",
        ]
        if self.labels:
            consts.append(f"    {' '.join(self.labels)} - label")
        states = " ".join(
            self._state(c, s) for c, t in enumerate(self.tables) for s in range(len(t.states))
        )
        modes = (
            "(mode-move) (mode-grasp) (mode-hold) (mode-place)" if self.manip else "(hand-empty)"
        )
        where = "(ee ?n - node)" if self.manip else "(robot ?n - node)"
        parts = [
            f";; ltlmanip export: {'manipulation' if self.manip else 'naive'} abstraction",
            *[f";; {line}" for line in n.legend()],
            f"(define (domain {self.name})",
            "  (:requirements :strips :typing :negative-preconditions :action-costs)",
            "  (:types obj node label)",
            "  (:constants",
            *consts,
            "  )",
            "  (:predicates (at ?o - obj ?l - node) (free ?l - node) (holding ?o - obj)",
            f"    {where} (is-loc ?n - node) (adj ?a ?b - node) (lab ?o - obj ?b - label)",
            f"    {modes} (ready) {' '.join(self._syncs())} (done)",
            f"    {states})",
            "  (:functions (total-cost) - number)",
        ]
        parts += self._world_actions()
        parts += self._read_actions()
        parts.append(")")
        return "\n".join(parts) + "\n"

    def _action(self, name, params, pre, eff, cost, sync) -> str:
        pre = ["(ready)", *pre]
        eff = list(eff) + (["(not (ready))", self._syncs()[0]] if sync else [])
        if cost:
            eff.append(f"(increase (total-cost) {cost})")
        return (
            f"  (:action {name}\n    :parameters ({params})\n"
            f"    :precondition (and {' '.join(pre)})\n    :effect (and {' '.join(eff)}))"
        )

    def _world_actions(self) -> list[str]:
        out, sync = [], self.sync_moves
        if self.manip:
            for mode, kind in (("move", "move"), ("hold", "hold")):
                out.append(
                    self._action(
                        kind,
                        "?a ?b - node",
                        [f"(mode-{mode})", "(ee ?a)", "(adj ?a ?b)"],
                        ["(not (ee ?a))", "(ee ?b)"],
                        1,
                        sync,
                    )
                )
            for name, frm, to in (
                ("begin-grasp", "move", "grasp"),
                ("begin-place", "hold", "place"),
            ):
                pre = [f"(mode-{frm})", "(ee ?l)", "(is-loc ?l)"]
                eff = [f"(not (mode-{frm}))", f"(mode-{to})"]
                out.append(self._action(name, "?l - node", pre, eff, 0, sync))
        else:
            pre = ["(robot ?a)", "(adj ?a ?b)"]
            out.append(
                self._action(
                    "move", "?a ?b - node", pre, ["(not (robot ?a))", "(robot ?b)"], 1, sync
                )
            )
        for loc, pddl in zip(self.scene.locations, self.locs, strict=True):
            labs = [self.names.get("label", lab) for lab in sorted(loc.labels)]
            gone = [f"(not (lab ?o {b}))" for b in labs]
            came = [f"(lab ?o {b})" for b in labs]
            if self.manip:
                g_pre, g_eff = (
                    ["(mode-grasp)", f"(ee {pddl})"],
                    ["(not (mode-grasp))", "(mode-hold)"],
                )
                p_pre, p_eff = (
                    ["(mode-place)", f"(ee {pddl})"],
                    ["(not (mode-place))", "(mode-move)"],
                )
            else:
                g_pre, g_eff = ["(hand-empty)", f"(robot {pddl})"], ["(not (hand-empty))"]
                p_pre, p_eff = [f"(robot {pddl})"], ["(hand-empty)"]
            g_pre.append(f"(at ?o {pddl})")
            g_eff += [f"(not (at ?o {pddl}))", f"(free {pddl})", "(holding ?o)", *gone]
            p_pre += ["(holding ?o)", f"(free {pddl})"]
            p_eff += [f"(at ?o {pddl})", f"(not (free {pddl}))", "(not (holding ?o))", *came]
            out.append(self._action(f"grasp-at-{pddl}", "?o - obj", g_pre, g_eff, 0, True))
            out.append(self._action(f"place-at-{pddl}", "?o - obj", p_pre, p_eff, 0, True))
        return out

    def _read_actions(self) -> list[str]:
        if self.single:
            return self._component_reads(0, "", "(ready)", with_accepts=True)
        out, after = [], [*self._syncs()[1:], "(ready)"]
        for c in range(len(self.tables)):
            out += self._component_reads(c, f"c{c}-", after[c], with_accepts=False)
        sinks = [a for a in self.accepting if a is not None]
        if len(sinks) == len(self.tables):  # a component that never accepts: no goal
            goal = " ".join(self._state(c, a) for c, a in enumerate(sinks))
            out.append(
                "  (:action accept\n    :parameters ()\n"
                f"    :precondition (and (ready) {goal})\n    :effect (done))"
            )
        return out

    def _component_reads(self, c: int, tag: str, then: str, *, with_accepts: bool) -> list[str]:
        """Component ``c``'s reads (named ``read-<tag>sN-K``; each adds ``then``, the fact
        of what comes next) and, ``with_accepts``, its ``accept-sN`` actions."""
        t, out, sync = self.tables[c], [], self._syncs()[c]
        names = self.names
        lits = [(names.get("obj", o), names.get("label", lab)) for o, lab in self.props[c]]
        for s in range(len(t.states)):
            if t.dead[s]:
                continue
            if t.accepting[s] and with_accepts:
                out.append(
                    f"  (:action accept-s{s}\n    :parameters ()\n"
                    f"    :precondition (and (ready) {self._state(c, s)})\n    :effect (done))"
                )
            for i, (pos, neg, nxt) in enumerate(t.reads[s]):
                if t.dead[nxt]:
                    continue
                test = [f"(lab {o} {b})" for k, (o, b) in enumerate(lits) if pos >> k & 1]
                test += [f"(not (lab {o} {b}))" for k, (o, b) in enumerate(lits) if neg >> k & 1]
                eff = [f"(not {sync})", then]
                if nxt != s:
                    eff += [f"(not {self._state(c, s)})", self._state(c, nxt)]
                out.append(
                    f"  (:action read-{tag}s{s}-{i}\n    :parameters ()\n"
                    f"    :precondition (and {sync} {self._state(c, s)} {' '.join(test)})\n"
                    f"    :effect (and {' '.join(eff)}))"
                )
        return out

    # -- problem ------------------------------------------------------------

    def problem(self) -> str:
        scene, n = self.scene, self.names
        init = [self._syncs()[0], *(self._state(c, 0) for c in range(len(self.tables)))]
        init.append("(= (total-cost) 0)")
        init.append("(mode-move)" if self.manip else "(hand-empty)")
        start = n.get("node", scene.start_area)
        init.append(f"({'ee' if self.manip else 'robot'} {start})")
        init += [f"(is-loc {x})" for x in self.locs]
        taken = {o.initial for o in scene.objects}
        init += [
            f"(free {p})"
            for loc, p in zip(scene.locations, self.locs, strict=True)
            if loc.name not in taken
        ]
        for obj, pddl in zip(scene.objects, self.objs, strict=True):
            init.append(f"(at {pddl} {n.get('node', obj.initial)})")
            init += [
                f"(lab {pddl} {n.get('label', b)})"
                for b in sorted(scene.location(obj.initial).labels)
            ]
        init += [f"(adj {a} {b})" for a, b in self._adjacency()]
        body = "\n    ".join(init)
        return (
            f"(define (problem {self.name}-problem) (:domain {self.name})\n"
            f"  (:init\n    {body})\n  (:goal (done))\n  (:metric minimize (total-cost)))\n"
        )

    def _adjacency(self) -> list[tuple[str, str]]:
        n = self.names
        if self.manip:
            pairs = set()
            for a, b in self.scene.graph.edges:
                pairs |= {
                    (n.get("node", a), n.get("node", b)),
                    (n.get("node", b), n.get("node", a)),
                }
            return sorted(pairs)
        sources = self.locs + self.areas
        return [(a, b) for a in sources for b in self.locs if a != b]


def _sink(table: DfaTable, c: int) -> int | None:
    """Component ``c``'s accepting state index (None: it never accepts). It must be a
    sink, as a co-safe formula's minimal DFA's one accepting state ("true") is, for the
    product of the components to accept as the conjunction does."""
    accepting = [s for s, a in enumerate(table.accepting) if a]
    if not accepting:
        return None
    if len(accepting) > 1 or any(nxt != accepting[0] for _, _, nxt in table.reads[accepting[0]]):
        raise ValueError(f"component {c}'s accepting states {accepting} are not one sink")
    return accepting[0]
