"""The co-design study of docs/codesign.md, run on hevis's own commands.

    cargo build --release
    python3 scripts/codesign_study.py            # writes docs/codesign_*.csv and the figure

Steps (every number comes from a hevis command; this script only chooses, counts and draws):
1. The sequential route: each of the thesis's Table 4.2 designs (k_s, c_s, R_c, k_v at
   R_l/R_c = 0.3) is given the lightest damper in the envelope that delivers its R_c and its
   electrical damping k_v^2 / ((1 + R_l/R_c) R_c), both within 1 % (then k_v is within 1 % too),
   found by `hevis optimize codesign --minimize damper_mass_kg` with those as constraints;
   or "none fits". The fitted dampers are then evaluated by `hevis sweep codesign` with the
   damper's mass ignored (the thesis's car) and placed in the car.
2. The co-design: `hevis optimize codesign` over the same damper variables and the car's k_s
   and c_s (the thesis's bounds), same envelope, same mass limit, same load ratio.
3. Hypervolumes of both sets at one reference point (2, 0.4, 0 for ride comfort, road holding
   and power), by the slicing method below; the co-design front's is checked against the one
   hevis reports.
Needs matplotlib for the figure only.
"""
import csv
import json
import os
import subprocess
import sys

HEVIS = os.environ.get("HEVIS", "target/release/hevis")
OUT = "docs"
ROAD = ["--preset", "thesis-table-4-1"]
LOAD_RATIO = "0.3"
# The thesis's envelope: the conductor tube at most 50.8 mm across (section 2.1.1, so that the
# oil has room outside it) and the electromagnetic part no longer than the prototype's main
# body, 307.975 mm; a steady coil temperature rise of at most 100 K on the road (class F
# insulation's 155 C with 40 C around it and a margin); the mass limit is the co-design's own.
# The same limits for both routes.
ENVELOPE = ["damper_outer_diameter_mm<=50.8", "damper_length_mm<=308", "temperature_rise_K<=100"]
MASS_LIMIT_KG = 2.5
DAMPER_SEARCH = [
    "--tau-m-over-tau-i", "lin:0.5:5:2",
    "--tau-mm", "lin:12.7:38.1:2",
    "--awg", "lin:22:34:2",
    "--coils-per-phase", "lin:1:16:2",
    "--poles", "lin:2:16:2",
    "--scale", "lin:0.5:1:2",
]
CAR_SEARCH = ["--ks", "lin:4000:30000:2", "--cs", "lin:100:3000:2"]
RUN = ["--population", "100", "--generations", "200", "--seed", "1", "-q"]
REFERENCE = (2.0, 0.4, 0.0)
# Thesis Table 4.2: ride comfort, road holding, power (W), k_s, c_s, R_c, k_v.
TABLE_4_2 = [
    ("case 1 (no priority)", 0.9947, 0.1847, 19.643, 9808.5, 189.7, 23.12, 197.55),
    ("case 2 (ride)", 0.8060, 0.2189, 15.563, 9161.1, 282.9, 31.60, 161.61),
    ("case 3 (road holding)", 1.1758, 0.1737, 20.851, 13684.9, 154.9, 12.71, 180.81),
    ("case 4 (power)", 1.2902, 0.1740, 21.196, 14032.8, 147.2, 13.28, 207.20),
]
INPUTS = ["tau_m_over_tau_i", "tau_mm", "awg", "coils_per_phase", "poles", "scale", "ks", "cs"]


def hevis(args):
    done = subprocess.run([HEVIS] + args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"hevis {' '.join(args)}: {done.stderr.strip()}")
    return done.stderr


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def constraints(items):
    out = []
    for c in items:
        out += ["--constraint", c]
    return out


def hypervolume(points, reference):
    """Hypervolume of minimised 3-D points dominated region up to `reference`, by slicing:
    sort by the first objective and add, slab by slab, the 2-D hypervolume of the points
    already passed."""
    pts = sorted(p for p in points if all(a < r for a, r in zip(p, reference)))
    total = 0.0
    for k, p in enumerate(pts):
        upper = pts[k + 1][0] if k + 1 < len(pts) else reference[0]
        if upper <= p[0]:
            continue
        front = sorted((q[1], q[2]) for q in pts[: k + 1])
        area, best = 0.0, reference[2]
        for j, (y, z) in enumerate(front):
            best = min(best, z)
            y_next = front[j + 1][0] if j + 1 < len(front) else reference[1]
            area += (y_next - y) * (reference[2] - best)
        total += (upper - p[0]) * area
    return total


def objectives(row):
    return (float(row["ride_comfort"]), float(row["road_holding"]), -float(row["power_W"]))


def sequential():
    results = []
    for name, ride, road, power, ks, cs, rc, kv in TABLE_4_2:
        ce = kv * kv / ((1 + float(LOAD_RATIO)) * rc)
        path = f"/tmp/hevis_codesign_{name.split()[1]}.csv"
        hevis(
            ["optimize", "codesign"] + ROAD + DAMPER_SEARCH
            + ["--ks", str(ks), "--cs", str(cs), "--rl-ratio", LOAD_RATIO,
               "--minimize", "damper_mass_kg"]
            + constraints(ENVELOPE + [
                f"ce_N_s_per_m>={0.99 * ce}", f"ce_N_s_per_m<={1.01 * ce}",
                f"rc_ohm>={0.99 * rc}", f"rc_ohm<={1.01 * rc}"])
            + RUN + ["-o", path]
        )
        feasible = [r for r in rows(path) if float(r["violation"]) == 0.0]
        entry = {"case": name, "ce_N_s_per_m": ce, "table": (ride, road, -power),
                 "ks": ks, "cs": cs, "rc": rc, "kv": kv}
        if feasible:
            best = min(feasible, key=lambda r: float(r["damper_mass_kg"]))
            entry["damper"] = {k: best[k] for k in INPUTS[:6]}
            fixed = []
            for k in INPUTS[:6]:
                fixed += ["--" + k.replace("_", "-"), best[k]]
            for convention in ["none", "stator-unsprung", "all-unsprung"]:
                row = rows_of(["sweep", "codesign"] + ROAD + fixed
                              + ["--ks", str(ks), "--cs", str(cs), "--rl-ratio", LOAD_RATIO,
                                 "--mass-convention", convention])[0]
                entry[convention] = row
        results.append(entry)
    return results


def rows_of(args):
    path = "/tmp/hevis_codesign_row.csv"
    hevis(args + ["-q", "-o", path])
    return rows(path)


def codesign():
    path = os.path.join(OUT, "codesign_front.csv")
    summary = hevis(
        ["optimize", "codesign"] + ROAD + DAMPER_SEARCH + CAR_SEARCH
        + ["--rl-ratio", LOAD_RATIO, "--hv-reference", ",".join(map(str, REFERENCE))]
        + constraints(ENVELOPE + [f"damper_mass_kg<={MASS_LIMIT_KG}"])
        + ["--population", "100", "--generations", "200", "--seed", "1", "-o", path]
    )
    return rows(path), summary.strip()


def strongest():
    """The most electrical damping a damper within the envelope gives (no temperature or mass
    limit): what the sequential route's designs are up against."""
    path = "/tmp/hevis_codesign_strongest.csv"
    hevis(["optimize", "codesign"] + ROAD + DAMPER_SEARCH
          + ["--rl-ratio", LOAD_RATIO, "--maximize", "ce_N_s_per_m"]
          + constraints(ENVELOPE[:2]) + RUN + ["-o", path])
    return max(float(r["ce_N_s_per_m"]) for r in rows(path) if float(r["violation"]) == 0.0)


def main():
    seq = sequential()
    front, summary = codesign()
    feasible = [r for r in front if float(r["violation"]) == 0.0]
    seq_points = [objectives(e["stator-unsprung"]) for e in seq
                  if "damper" in e and float(e["stator-unsprung"]["damper_mass_kg"]) <= MASS_LIMIT_KG]
    ideal_points = [e["table"] for e in seq]
    hv_front = hypervolume([objectives(r) for r in feasible], REFERENCE)
    report = {
        "hevis_summary": summary,
        "hypervolume_codesign": hv_front,
        "hypervolume_sequential": hypervolume(seq_points, REFERENCE),
        "hypervolume_table_4_2_massless_unbuilt": hypervolume(ideal_points, REFERENCE),
        "codesign_feasible": len(feasible),
        "strongest_ce_in_envelope_N_s_per_m": strongest(),
        "sequential": [
            {k: v for k, v in e.items() if k not in ("none", "stator-unsprung", "all-unsprung")}
            | {c: {k: e[c][k] for k in ["ride_comfort", "road_holding", "power_W",
                                         "damper_mass_kg", "ms_used_kg", "mu_used_kg",
                                         "kv_V_s_per_m", "rc_ohm", "temperature_rise_K",
                                         "current_density_peak_A_per_mm2"]}
               for c in ("none", "stator-unsprung", "all-unsprung") if c in e}
            for e in seq
        ],
    }
    with open(os.path.join(OUT, "codesign_study.json"), "w") as f:
        json.dump(report, f, indent=1)
    print(json.dumps(report, indent=1))
    plot(feasible, seq, os.path.join(OUT, "codesign_front.png"))


def plot(front, seq, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    sc = ax.scatter([float(r["ride_comfort"]) for r in front],
                    [float(r["road_holding"]) for r in front],
                    c=[float(r["power_W"]) for r in front], cmap="viridis", s=18,
                    label="co-design front (damper in the car)")
    fig.colorbar(sc, ax=ax, label="harvested power (W)")
    for e in seq:
        ax.scatter(*e["table"][:2], marker="o", facecolors="none", edgecolors="grey", s=60)
        ax.annotate(e["case"].split(" (")[0], e["table"][:2], textcoords="offset points",
                    xytext=(6, -10), fontsize=7, color="grey")
        if "damper" in e:
            row = e["stator-unsprung"]
            ax.scatter(float(row["ride_comfort"]), float(row["road_holding"]), marker="x",
                       color="red", s=60)
    ax.scatter([], [], marker="o", facecolors="none", edgecolors="grey",
               label="Table 4.2 as printed (no damper built)")
    ax.scatter([], [], marker="x", color="red", label="sequential: Table 4.2 with its damper")
    ax.set_xlabel("ride comfort (m/s$^2$)")
    ax.set_ylabel("road holding (-)")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title("hevis optimize codesign, 100 x 200, thesis road", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


if __name__ == "__main__":
    main()
