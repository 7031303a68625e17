"""Which RMS band reproduces thesis Tables 4.1/4.2? For the justification of the
thesis-table-4-1 preset in notes/suspension-cli-README.md.

For each band (lower edge 0, 1, 2, 5 rad/s; upper edge 100 rad/s to inf) prints the worst
relative error over the 17 published numbers (six rows, three objectives; the conventional car
has no power) at G_r = 64e-7 and 60 mph, evaluated by the CLI as one sweep per row:
`hevis sweep suspension --band-lo-rad-s list:... --band-hi-rad-s list:...`.
Build first: cargo build --release -p hevis-cli. Run from the repository root.
"""
import collections
import subprocess

HEVIS = "target/release/hevis"
ROWS = [("20053", "1388", "10", "0", 1.0138, 0.1916, None),
        ("20053", "955.3", "10", "75", 1.0172, 0.1903, 6.9599),
        ("9808.5", "189.7", "23.12", "197.55", 0.9947, 0.1847, 19.643),
        ("9161.1", "282.9", "31.60", "161.61", 0.8060, 0.2189, 15.563),
        ("13684.9", "154.9", "12.71", "180.81", 1.1758, 0.1737, 20.851),
        ("14032.8", "147.2", "13.28", "207.20", 1.2902, 0.1740, 21.196)]
LOWER = "list:0,1,2,5"
UPPER = "list:100,150,157.08,180,190,195,200,205,210,250,300,1000,inf"

worst = collections.defaultdict(float)
for ks, cs, rc, kv, f1, f2, power in ROWS:
    out = subprocess.run([HEVIS, "sweep", "suspension", "--ks", ks, "--cs", cs, "--rc", rc, "--kv", kv,
                          "--speed", "26.8224", "--road-gr", "6.4e-6",
                          "--band-lo-rad-s", LOWER, "--band-hi-rad-s", UPPER, "--columns",
                          "band_lo_rad_s,band_hi_rad_s,ride_comfort,road_holding,power_W"],
                         check=True, capture_output=True, text=True).stdout.splitlines()[1:]
    for line in out:
        lo, hi, g1, g2, p = line.split(",")
        errors = [abs(float(g1) / f1 - 1), abs(float(g2) / f2 - 1)]
        if power is not None:
            errors.append(abs(float(p) / power - 1))
        worst[(float(lo), hi)] = max(worst[(float(lo), hi)], max(errors))

for lo in sorted({lo for lo, _ in worst}):
    cells = [f"{hi}: {100 * e:.3f}%" for (l, hi), e in worst.items() if l == lo]
    print(f"lo {lo:g} rad/s | " + " | ".join(cells))
