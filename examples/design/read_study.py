"""What a design study's numbers allow one to conclude: the statistics docs/design-study.md quotes.

    python examples/design/read_study.py DIR        # DIR: the --out folder of `fivehand design`

Reads ``DIR/seeds.csv`` (one row per hand x object x mu x seed) and prints, for the success rate,
the best epsilon and the least force over weight (each averaged over the objects and mu of one
seed):

* per hand, the mean and standard deviation over the seeds;
* Pearson's r of the per-seed values with HL over all hands, with its p-value;
* every pair of hands compared seed by seed (all hands saw the same seeds): the mean paired
  difference with its 95 % Student-t interval, and how many of these intervals exclude zero
  against how many would by chance (5 %).

Needs pandas, which the ``notebooks`` and ``test`` extras install (``make test`` and ``make lab`` do).
"""

from __future__ import annotations

import itertools
import sys
from pathlib import Path

import pandas as pd
from scipy import stats

METRICS = ("success_rate", "best_epsilon", "force_ratio")


def per_seed(seeds: pd.DataFrame) -> pd.DataFrame:
    """Each metric averaged over the objects and mu of each hand and seed (rows: label, seed)."""
    return seeds.groupby(["label", "seed"]).agg(hl=("hl", "first"), **{m: (m, "mean") for m in METRICS})


def paired(table: pd.DataFrame, a: str, b: str, metric: str) -> tuple[float, float, float]:
    """Mean of ``a - b`` over the seeds both have, and its 95 % Student-t interval."""
    d = (table.loc[a, metric] - table.loc[b, metric]).dropna()
    mean = float(d.mean())
    if len(d) < 2:
        return mean, float("nan"), float("nan")
    half = float(stats.t.ppf(0.975, len(d) - 1) * d.std(ddof=1) / len(d) ** 0.5)
    return mean, mean - half, mean + half


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    seeds = Path(argv[0]) / "seeds.csv"
    if not seeds.is_file():
        print(f"read_study.py: {seeds} not found: give the --out folder of `fivehand design`", file=sys.stderr)
        return 2
    table = per_seed(pd.read_csv(seeds))
    hands = sorted(table.index.get_level_values("label").unique(), key=lambda h: table.loc[h, "hl"].iloc[0])
    print("per hand, mean ± std over the seeds:")
    for h in hands:
        cells = "  ".join(f"{m} {table.loc[h, m].mean():.3f} ± {table.loc[h, m].std(ddof=1):.3f}" for m in METRICS)
        print(f"  {h:<12} HL {table.loc[h, 'hl'].iloc[0]:.3f}  {cells}")
    print("correlation with HL over every hand and seed:")
    for m in METRICS:
        ok = table[m].notna()
        r, p = stats.pearsonr(table.loc[ok, "hl"], table.loc[ok, m])
        print(f"  {m}: r = {r:+.2f}, p = {p:.3f} ({int(ok.sum())} values)")
    pairs = list(itertools.combinations(hands, 2))
    beyond = []
    for m in METRICS:
        for a, b in pairs:
            mean, lo, hi = paired(table, b, a, m)  # the larger hand (b) minus the smaller
            if lo > 0 or hi < 0:
                beyond.append(f"  {m}: {b} - {a} = {mean:+.3f} [{lo:+.3f}, {hi:+.3f}]")
    n = len(pairs) * len(METRICS)
    print(f"paired comparisons: {len(beyond)} of {n} exclude zero at 95 % (about {0.05 * n:.0f} would by chance)")
    print("\n".join(beyond))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
