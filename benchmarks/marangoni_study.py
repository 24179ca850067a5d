"""Plot the heated-cavity profiles (cases/validation/marangoni_cavity.py) against Eq. 6.74.

    python benchmarks/marangoni_study.py OUT.png RESULTS_DIR [RESULTS_DIR ...]

Each RESULTS_DIR is a run of the case (its summary.json holds the y-averaged u_x(z) at
x = L/2, averaged over the last third of the run); the figure shows them with the analytic
profile u_x(z) = sigma_T dT z/(4 eta H L) (3 z - 2 H) and prints a table row per run.
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(out, dirs):
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    p = None
    print("| L/dx | delta_s | particles | steps | wall time [s] | error u_x(z) | u_x surface layer "
          "(Eq. 6.74 there) | layer / columns | force per area / tau |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for marker, d in zip("osd^v<>", dirs):
        s = json.load(open(Path(d) / "summary.json"))
        p = s["parameters"]
        m = s["metrics"]
        H = p["L"] / 8.0
        z = np.array(m["profile_z"]) / H
        # runs made before the setting existed: normalised if the term reports its scale
        delta = p.get("marangoni_delta") or (
            "normalised" if "delta_scale_max" in s.get("terms", {}).get("marangoni", {})
            else "1/dx")
        fr = "" if p.get("Fr", 6.76e-2) == 6.76e-2 else f", Fr {p['Fr']:g}"
        ax.plot(m["profile_u"], z, marker, label=f"SPH L/dx = {p['L_over_dx']:g} "
                f"(delta_s {delta}{fr})")
        share = m.get("force_per_area_over_tau")
        print(f"| {p['L_over_dx']:g} | {delta} | {s['particles']} | {s['steps']} "
              f"| {s['wall_time_s']:.0f} | {s['errors']['u_x_profile']:.4f} | {m['u_surface']:.4f} "
              f"({m['u_surface_exact']:.4f}) | {m['layer_particles_over_columns']:.3f} "
              f"| {'-' if share is None else f'{share:.3f}'} |")
    L, H = p["L"], p["L"] / 8.0
    tau = p["sigma_T"] * p["dT"] / L
    zz = np.linspace(0, H, 200)
    ax.plot(tau * zz / (4 * p["eta"] * H) * (3 * zz - 2 * H), zz / H, "k-", label="Eq. 6.74")
    ax.axvline(0, color="0.8", lw=0.8)
    ax.set_xlabel("u_x(L/2, z) [m/s] (averaged over y)")
    ax.set_ylabel("z / H")
    ax.set_title("Marangoni flow in a heated cavity (Sec. 6.2.3.6)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
