"""Product-search speed: Dijkstra nodes generated per second, and the thesis' Table 5.2 sweep.

    python bench/bench_search.py [--runs N] [--skip-large]

Prints two tables. (1) Table 5.1-style rows: bar k=2..6 with phi3 (k=4 is
the headline), the Figure 5.1 bar with phi1/phi2, the serving table with
phi4; (2) Table 5.2: serving task, manip vs naive, 3-5 objects in 6-12
locations. Each cell is the best of N runs (fewest interference from other
processes); the thesis' |P| is printed beside ours. Every guide is checked.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ltlmanip.abstraction import ABSTRACTIONS  # noqa: E402
from ltlmanip.api import load_problem  # noqa: E402
from ltlmanip.planning import check_guide, dijkstra  # noqa: E402

TABLE_5_1 = [
    # scene, spec, thesis |Aφ|, thesis |P|, thesis Ttask (s)
    ("bar_k3_occupied", "bar_phi1", 2, 44_100, 2.76),
    ("bar_k3_occupied", "bar_phi2", 27, 75_511, 33.12),
    ("bar_k2", "bar_phi3_k2", 4, 30_888, 1.56),
    ("bar_k3", "bar_phi3_k3", 8, 273_564, 17.06),
    ("bar_k4", "bar_phi3_k4", 16, 1_692_432, 119.46),
    ("bar_k5", "bar_phi3_k5", 32, None, None),
    ("bar_k6", "bar_phi3_k6", 64, None, None),
    ("serving", "serving_phi4", 27, 19_370, 0.94),
]
TABLE_5_2 = [
    # scene, |obj|, |L|, thesis manip (s, |P|), thesis naive (s, |P|), thesis % speed-up
    ("serving", 3, 6, (0.883, 19_370), (1.12, 8_941), 26.8),
    ("serving_L8_O3", 3, 8, (2.28, 66_164), (4.84, 31_137), 71.6),
    ("serving_L10_O3", 3, 10, (7.51, 168_966), (15.5, 80_461), 106.4),
    ("serving_L12_O3", 3, 12, (16.2, 360_800), (39.8, 173_185), 145.7),
    ("serving_L6_O4", 4, 6, (4.03, 77_246), (5.34, 35_653), 32.5),
    ("serving_L6_O5", 5, 6, (12.6, 228_540), (16.8, 105_481), 26.8),
]


def measure(scene: str, spec: str, abstraction: str, runs: int):
    problem = load_problem(ROOT / "scenes" / f"{scene}.toml", ROOT / "specs" / f"{spec}.ltl")
    graph = ABSTRACTIONS[abstraction](problem.scene, tuple(problem.dfa.propositions))
    results = [dijkstra(graph, problem.dfa) for _ in range(runs)]
    best = min(results, key=lambda r: r.stats.time)
    check_guide(problem.scene, problem.dfa, best.guide, abstraction=abstraction)
    return problem.dfa.size, best


def fmt(value, spec: str = ",") -> str:
    return "-" if value is None else format(value, spec)


def table_5_1(runs: int, skip_large: bool) -> None:
    print("Dijkstra, manipulation abstraction (thesis Table 5.1 scenarios)")
    head = (
        f"{'scene':<17}{'spec':<14}{'|Aφ|':>5}{'thesis':>7}{'|P|':>11}{'thesis |P|':>12}"
        f"{'expanded':>11}{'T (s)':>9}{'thesis T':>9}{'nodes/s':>10}{'cost':>6}"
    )
    print(head + "\n" + "-" * len(head))
    for scene, spec, t_size, t_p, t_time in TABLE_5_1:
        if skip_large and scene in ("bar_k5", "bar_k6"):
            continue
        size, r = measure(scene, spec, "manip", runs)
        s = r.stats
        print(
            f"{scene:<17}{spec:<14}{size:>5}{t_size:>7}{s.generated:>11,}{fmt(t_p):>12}"
            f"{s.expanded:>11,}{s.time:>9.3f}{fmt(t_time, '.2f'):>9}"
            f"{s.generated / s.time:>10,.0f}{s.cost:>6g}"
        )


def table_5_2(runs: int) -> None:
    print("\nTable 5.2 sweep: serving task phi4, manip vs naive (thesis values in brackets)")
    head = (
        f"{'|obj|':>5}{'|L|':>4}{'manip |P|':>22}{'manip T (s)':>20}{'naive |P|':>22}"
        f"{'naive T (s)':>20}{'% speed-up':>18}{'manip n/s':>11}{'naive n/s':>11}"
    )
    print(head + "\n" + "-" * len(head))
    for scene, objs, locs, t_manip, t_naive, t_speed in TABLE_5_2:
        _, m = measure(scene, "serving_phi4", "manip", runs)
        _, n = measure(scene, "serving_phi4", "naive", runs)
        assert m.guide.counts()["grasp"] == n.guide.counts()["grasp"]
        speed = 100.0 * (n.stats.time / m.stats.time - 1.0)
        print(
            f"{objs:>5}{locs:>4}"
            f"{f'{m.stats.generated:,} [{t_manip[1]:,}]':>22}"
            f"{f'{m.stats.time:.4f} [{t_manip[0]}]':>20}"
            f"{f'{n.stats.generated:,} [{t_naive[1]:,}]':>22}"
            f"{f'{n.stats.time:.4f} [{t_naive[0]}]':>20}"
            f"{f'{speed:.1f} [{t_speed}]':>18}"
            f"{m.stats.generated / m.stats.time:>11,.0f}{n.stats.generated / n.stats.time:>11,.0f}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3, help="runs per cell; the fastest is shown")
    parser.add_argument("--skip-large", action="store_true", help="skip bar k=5 and k=6")
    args = parser.parse_args()
    print(f"Python {sys.version.split()[0]}, best of {args.runs} runs\n")
    table_5_1(args.runs, args.skip_large)
    table_5_2(args.runs)


if __name__ == "__main__":
    main()
