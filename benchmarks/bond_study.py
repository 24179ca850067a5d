"""Drop height against Bond number (thesis Sec. 6.2.3.4): table and plot from sessile-drop runs.

Each RUN_DIR is a results folder of ``cases/validation/sessile_drop.py`` run with ``--set
bond=Bo`` (and the same contact angle).  Writes ``bond_study.png`` into ``--out`` (default
docs/figures): H/r0 against Bo per resolution, with the capillary-free cap height of Eq. 6.66
and the gravity-dominated limit H_inf = 2 sqrt(sigma/(rho g)) sin(Theta/2) of Eq. 6.69; prints
a markdown table (Bo, resolution, particles, steps, wall time, H/r0, H/H_0, H_inf/r0, the
error against H_inf where Bo >= 10).

    python benchmarks/bond_study.py /tmp/bond_8_* /tmp/bond_12_* --out docs/figures
"""
import argparse
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(dirs):
    rows = []
    for d in dirs:
        path = os.path.join(d, "summary.json")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            s = json.load(f)
        if s.get("metrics", {}).get("bond") is None:
            continue
        rows.append(s)
    return sorted(rows, key=lambda s: (s["parameters"]["r0_over_dx"], s["metrics"]["bond"]))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs",
                                                  "figures"))
    args = ap.parse_args(argv)
    rows = load(args.runs)
    if not rows:
        raise SystemExit("no sessile-drop run with bond > 0 among the folders given")
    print("| Bo | r0/dx | particles | steps | wall s | H/r0 | H/H_0 | H_inf/r0 (6.69) | "
          "H vs H_inf |")
    print("|---|---|---|---|---|---|---|---|---|")
    fig, ax = plt.subplots(figsize=(6, 4))
    for res in sorted({s["parameters"]["r0_over_dx"] for s in rows}):
        sel = [s for s in rows if s["parameters"]["r0_over_dx"] == res]
        h0 = sel[0]["metrics"]["H_over_r0"]          # the smallest Bond number: H_0
        bo = [s["metrics"]["bond"] for s in sel]
        h = [s["metrics"]["H_over_r0"] for s in sel]
        ax.semilogx(bo, h, "o-", label=f"parsph, r0/dx = {res:g}")
        for s in sel:
            m = s["metrics"]
            err = (f"{(m['H_over_r0'] - m['H_inf_over_r0']) / m['H_inf_over_r0']:+.1%}"
                   if m["bond"] >= 10 else "-")
            print(f"| {m['bond']:g} | {res:g} | {s['particles']} | {s['steps']} | "
                  f"{s['wall_time_s']:.0f} | {m['H_over_r0']:.3f} | {m['H_over_r0'] / h0:.3f} | "
                  f"{m['H_inf_over_r0']:.3f} | {err} |")
    m = rows[0]["metrics"]
    theta = math.radians(m["theta_inf_deg"])
    # H_inf / r0 = 2 sqrt(sigma / (rho g)) sin(theta/2) / r0 with g = Bo sigma / (rho r0^2):
    # 2 sin(theta/2) / sqrt(Bo), times r0 / r0_eff as the case reports it
    scale = m["H_inf_over_r0"] * math.sqrt(m["bond"]) / (2 * math.sin(theta / 2))
    b = np.logspace(-3, 2, 100)
    ax.semilogx(b, 2 * np.sin(theta / 2) / np.sqrt(b) * scale, "k--",
                label="H_inf, Eq. 6.69 (gravity-dominated)")
    ax.axhline(m["H_exact_over_r0"], color="grey", ls=":", label="cap without gravity, Eq. 6.66")
    ax.set_ylim(0, 1.2 * max(m["H_exact_over_r0"], max(s["metrics"]["H_over_r0"] for s in rows)))
    ax.set_xlabel("Bond number rho g r0^2 / sigma")
    ax.set_ylabel("drop height H / r0")
    ax.set_title(f"sessile drop, Theta_inf = {m['theta_inf_deg']:g} deg")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(args.out, exist_ok=True)
    fig.savefig(os.path.join(args.out, "bond_study.png"), dpi=110)


if __name__ == "__main__":
    main()
