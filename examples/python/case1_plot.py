# Needs the examples extra (matplotlib): pip install "coxswain[examples]"
"""Reproduce the paper's Case 1 (SPEC §9, FT-ORDCL and FT-NN, 300 s) and plot the paths and
the distance error with matplotlib.

    python examples/python/case1_plot.py [--out case1.png]
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import coxswain  # noqa: E402

SCENARIO = Path(__file__).resolve().parents[2] / "scenarios" / "case1.toml"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="case1.png", help="the PNG to write")
    args = parser.parse_args()

    runs = {scheme: coxswain.run(SCENARIO, controller=scheme) for scheme in ("ft-ordcl", "ft-nn")}
    fig, (paths, errors) = plt.subplots(1, 2, figsize=(11, 4.5))
    first = runs["ft-ordcl"].columns
    paths.plot(first["x_d"], first["y_d"], "k--", lw=1, label="desired")
    for (scheme, r), style in zip(runs.items(), ("-", "--")):
        c = r.columns
        paths.plot(c["x"], c["y"], style, label=scheme)
        errors.plot(c["t"], c["z_e"], style, label=scheme)
        print(f"{scheme}: {r.status}, IAE of z_e = {r.metrics['iae_z_e']:.2f} m·s, "
              f"steady max |z_e| = {r.metrics['ss_max_abs_z_e']:.3g} m")
    paths.set(xlabel="x (m)", ylabel="y (m)", aspect="equal", title="Case 1: paths")
    errors.set(xlabel="t (s)", ylabel="z_e (m)", title="distance error", ylim=(-2, 12))
    for ax in (paths, errors):
        ax.legend()
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
