"""Plot the twin-tube damper's force-displacement and force-velocity loops from hevis's CSV.

The CSV comes from hevis itself:
    hevis simulate hydraulic --freq-hz 10 --amp-mm 4 -o docs/hydraulic_loop_10hz_4mm.csv
    python3 scripts/plot_hydraulic_loop.py docs/hydraulic_loop_10hz_4mm.csv docs/hydraulic_loop_10hz_4mm.png
(the example `hydraulic_loop`'s CSV, with displacement_m, is read too).
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path_in: str, path_out: str) -> None:
    with open(path_in, newline="") as f:
        rows = list(csv.DictReader(f))
    if "displacement_mm" in rows[0]:
        x_mm = [float(r["displacement_mm"]) for r in rows]
    else:
        x_mm = [1e3 * float(r["displacement_m"]) for r in rows]
    v = [float(r["velocity_m_per_s"]) for r in rows]
    force = [float(r["force_N"]) for r in rows]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    a.plot(x_mm, force, color="tab:blue")
    a.set_xlabel("displacement (mm, + = extension)")
    a.set_ylabel("force on rod (N, + = pushes rod out)")
    a.set_title("force-displacement")
    b.plot(v, force, color="tab:red")
    b.set_xlabel("velocity (m/s)")
    b.set_title("force-velocity")
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color="k", lw=0.5)
    fig.suptitle("hevis default twin-tube damper, 10 Hz, 4 mm (settled cycle)")
    fig.savefig(path_out, dpi=120)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
