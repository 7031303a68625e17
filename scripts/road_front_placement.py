#!/usr/bin/env python3
"""Where each controlled car of `hevis sweep road` sits against the chapter-4 Pareto front of
`hevis optimize suspension` (ride comfort and road holding minimised, harvested power
maximised), for docs/semi-active.md. Standard library only.

    hevis optimize suspension --road-class C -q -o front_c.csv
    hevis sweep road --road-class C --controller list:skyhook-onoff,skyhook,groundhook,hybrid,max-power \\
        --duration-s 120 --settle-s 2 -q -o ctrl_c.csv
    hevis sweep road --road-class C --controller fixed --rl-ohm list:0.1,5.62,56.2,562 \\
        --duration-s 120 --settle-s 2 -q -o fixed_c.csv
    python3 scripts/road_front_placement.py front_c.csv ctrl_c.csv fixed_c.csv

For each car: how many front designs dominate it (no worse in all three objectives, better in
one), how many it dominates, and the front design nearest to it with the objectives scaled by
the front's ranges.
"""
import csv
import sys

OBJECTIVES = [("ride_comfort", -1), ("road_holding", -1), ("power_W", 1)]


def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r.get("status", "ok") == "ok"]


def values(row):
    return [float(row[name]) for name, _ in OBJECTIVES]


def dominates(a, b):
    better = [sense * (x - y) for (_, sense), x, y in zip(OBJECTIVES, a, b)]
    return all(d >= 0 for d in better) and any(d > 0 for d in better)


def main():
    front = [r for r in rows(sys.argv[1]) if r.get("rank", "0") == "0"]
    points = [values(r) for r in front]
    spans = [max(p[k] for p in points) - min(p[k] for p in points) or 1.0 for k in range(3)]
    print("| car | ride_comfort | road_holding | power_W | front designs dominating it | "
          "front designs it dominates | nearest front design (k_s, c_s, R_c, k_v, R_l/R_c): comfort, holding, power |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for path in sys.argv[2:]:
        for car in rows(path):
            v = values(car)
            name = car["controller"]
            if name == "fixed":
                name += f" R_l = {float(car['rl_ohm']):g} ohm"
            over = sum(dominates(p, v) for p in points)
            under = sum(dominates(v, p) for p in points)
            nearest = min(range(len(points)), key=lambda i: sum(
                ((points[i][k] - v[k]) / spans[k]) ** 2 for k in range(3)))
            d = front[nearest]
            design = ", ".join(f"{float(d[k]):.4g}" for k in ["ks", "cs", "rc", "kv", "rl_ratio"])
            objectives = ", ".join(f"{x:.4g}" for x in points[nearest])
            print(f"| {name} | {v[0]:.4g} | {v[1]:.4g} | {v[2]:.3g} | {over} of {len(points)} | "
                  f"{under} | ({design}): {objectives} |")


if __name__ == "__main__":
    main()
