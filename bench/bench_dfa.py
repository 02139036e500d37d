"""Benchmark DFA construction: nested-F chains and conjunctions of F terms.

Prints one row per formula: propositions, |Aφ|, transitions, best-of-N build
time, and the cost of ``step_mask`` on a memoised hit and on a first miss.

    python bench/bench_dfa.py [--repeat N] [--chain 20] [--conj 10]
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ltlmanip.automaton import build_dfa
from ltlmanip.ltl import parse


def chain(n: int) -> str:
    text = f"F a{n}@x"
    for i in range(n - 1, 0, -1):
        text = f"F (a{i}@x & {text})"
    return text


def conjunction(k: int) -> str:
    return " & ".join(f"F a{i}@x" for i in range(1, k + 1))


def best_build(text: str, repeat: int):
    formula, best, dfa = parse(text), float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        dfa = build_dfa(formula)
        best = min(best, time.perf_counter() - start)
    return dfa, best


def step_costs(dfa, samples: int = 20000) -> tuple[float, float]:
    """(µs per memoised step_mask, µs per first-time step_mask) on random (state, letter).

    ``dfa`` must not have stepped yet (a freshly built one has an empty memo).
    """
    rnd = random.Random(0)
    n = len(dfa.propositions)
    pairs = [(rnd.randrange(dfa.num_states), rnd.getrandbits(n)) for _ in range(samples)]
    first = list(dict.fromkeys(pairs))  # each pair once, so every step here is a miss
    step = dfa.step_mask
    start = time.perf_counter()
    for s, m in first:
        step(s, m)
    miss = (time.perf_counter() - start) / len(first) * 1e6
    start = time.perf_counter()
    for _ in range(5):
        for s, m in pairs:
            step(s, m)
    hit = (time.perf_counter() - start) / (5 * samples) * 1e6
    return hit, miss


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="builds per formula (best kept)")
    parser.add_argument("--chain", type=int, default=20, help="nesting depth of the F chain")
    parser.add_argument("--conj", type=int, default=10, help="largest conjunction of F terms")
    args = parser.parse_args()
    rows = [(f"chain of {args.chain} nested F", chain(args.chain))]
    rows += [(f"conjunction of {k} F", conjunction(k)) for k in range(1, args.conj + 1)]
    header = f"{'formula':<28} {'props':>5} {'|Aφ|':>6} {'trans':>7} {'build ms':>10} "
    header += f"{'hit µs':>7} {'miss µs':>8}"
    print(header)
    print("-" * len(header))
    for name, text in rows:
        dfa, seconds = best_build(text, args.repeat)
        hit, miss = step_costs(dfa)
        print(
            f"{name:<28} {len(dfa.propositions):>5} {dfa.size:>6} {len(dfa.transitions):>7} "
            f"{seconds * 1e3:>10.2f} {hit:>7.3f} {miss:>8.2f}"
        )


if __name__ == "__main__":
    main()
