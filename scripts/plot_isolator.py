"""Plot the isolator's transmissibility against frequency, per controller, from hevis's sweeps.

    hevis sweep isolator --freq-hz log:2:30:40 --controller list:off,pi,smc -q \
        --columns case,freq_hz,controller,transmissibility,reduction_pct,linear_off,status \
        -o docs/isolator_accel.csv
    hevis sweep isolator --case force --freq-hz log:2:30:40 --controller list:off,pid,smc,fl -q \
        --columns case,freq_hz,controller,transmissibility,reduction_pct,linear_off,status \
        -o docs/isolator_force.csv
    python3 scripts/plot_isolator.py docs/isolator_accel.csv docs/isolator_force.csv docs/isolator_transmissibility.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    series = {}
    for r in rows:
        series.setdefault(r["controller"], []).append(
            (float(r["freq_hz"]), float(r["transmissibility"]), float(r["linear_off"]))
        )
    return series


def main(accel, force, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for ax, path, ylabel, title in [
        (axes[0], accel, "T_a", "acceleration transmissibility (load 60 kg on a moving base)"),
        (axes[1], force, "T_f (N s^2/m)", "force transmissibility (top locked)"),
    ]:
        series = read(path)
        for name, points in series.items():
            f = [p[0] for p in points]
            ax.loglog(f, [p[1] for p in points], label=name, marker="." if name != "off" else None)
        off = series["off"]
        ax.loglog([p[0] for p in off], [p[2] for p in off], "k:", lw=1, label="off, linearised closed form")
        ax.set_xticks([2, 3, 5, 10, 20, 30])
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("base frequency (Hz), 0.5 mm amplitude")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("hevis default isolator (2 stacks, Table 5.3, 1 psi, 0.5 l tank), default gains, 1 kHz")
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3])
