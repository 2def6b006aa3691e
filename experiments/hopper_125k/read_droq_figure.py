"""
Issue 58 step 4 (Hopper-v2) and issue 73 step 4 (Walker2d-v2, Ant-v2): what the DroQ repository's figure shows for
SAC, REDQ and DroQ at 115K-125K env steps.

The figure is ``figures/UpKUCode-BoREDQCode.jpg`` of github.com/TakuyaHiraoka/Dropout-Q-Functions-for-Doubly-Efficient-
Reinforcement-Learning (its README: "Bottom figures show performance on REDQ original codebase", "See Figures 2 and
14 in my paper"); its bottom row is Hopper-v2 to 1.25e5 environment interactions, then Walker2d-v2 and Ant-v2 to 3e5.
Each curve is read where its colour (seaborn's deep palette, the figure's legend) lies in each pixel column of the
window: the median row of the matching pixels, turned into a return through the panel's axis, calibrated on its tick
labels (:data:`PANELS`: the rows of the "0" label and the top one, the columns of the first and last x label, each
label's ink centre). Where two curves cross, the one drawn on top hides the other, so a reading is the curve's level
to within about 150 (Hopper's panel; Walker2d's and Ant's are 2.4 times coarser in env steps per pixel column and 1.5
and 2.0 times in return per pixel row), not a published number with a spread. The figure is not in this repository; give
its path:

    python experiments/hopper_125k/read_droq_figure.py ../refs/DroQ/figures/UpKUCode-BoREDQCode.jpg [--panel Walker2d-v2]
"""

import argparse
from collections.abc import Mapping

import numpy as np
from PIL import Image

# the bottom-left panel of the figure (1335 x 542 pixels): its legend's colours and its axis, from the tick labels
COLOURS = {"SAC": (76, 114, 176), "REDQ": (221, 132, 82), "DroQ": (196, 78, 82)}
PANEL_ROWS = (290, 492)
Y_ZERO, PX_PER_1000 = 489.0, (489.0 - 297.5) / 4  # rows of the tick labels "0" and "4000"
X_ZERO, PX_PER_100K = 65.5, 220.0  # columns of the tick labels "0.00" and "1.00" (x 1e5)
#: each bottom-row panel's axis: (row of the "0" label, pixel rows per 1000 of return, column of x = 0, columns per 1e5)
PANELS = {
    "Hopper-v2": (Y_ZERO, PX_PER_1000, X_ZERO, PX_PER_100K),
    "Walker2d-v2": (488.07, (488.07 - 299.31) / 6, 388.0, (620.5 - 388.0) / 2.5),  # "0", "6000"; "0.0", "2.5"
    "Ant-v2": (455.93, (455.93 - 314.19) / 6, 717.0, (949.5 - 717.0) / 2.5),  # "0", "6000"; "0.0", "2.5"
}


def read_curves(
    image: np.ndarray,
    colours: Mapping[str, tuple[int, int, int]],
    window: tuple[float, float],
    rows: tuple[int, int] = PANEL_ROWS,
    tolerance: float = 45.0,
    axis: tuple[float, float, float, float] = PANELS["Hopper-v2"],
) -> dict[str, dict[str, float]]:
    """
    :param image: the figure's pixels, height x width x RGB
    :param colours: each curve's colour
    :param window: the env steps read, first and last
    :param rows: the panel's first and last pixel row
    :param tolerance: the largest RGB distance from a curve's colour that counts as the curve
    :param axis: the panel's calibration, an entry of :data:`PANELS`
    :return: per curve: its mean return over the window's pixel columns, the lowest and highest, and how many columns
        showed it
    """
    y_zero, px_per_1000, x_zero, px_per_100k = axis
    first, last = (round(x_zero + steps / 1e5 * px_per_100k) for steps in window)
    found = {}
    for name, colour in colours.items():
        values = []
        for x in range(first, last + 1):
            column = image[rows[0] : rows[1], x].astype(float)
            matching = np.where(np.linalg.norm(column - np.array(colour, dtype=float), axis=1) < tolerance)[0]
            if len(matching):
                values.append((y_zero - (np.median(matching) + rows[0])) / px_per_1000 * 1000)
        if values:
            found[name] = {"mean": float(np.mean(values)), "low": float(min(values)), "high": float(max(values)),
                           "columns": len(values)}  # fmt: skip
    return found


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("figure", help="figures/UpKUCode-BoREDQCode.jpg of the DroQ repository")
    parser.add_argument("--window", type=float, nargs=2, default=(115_000, 125_000), help="env steps read")
    parser.add_argument("--panel", choices=sorted(PANELS), default="Hopper-v2", help="the bottom-row panel read")
    args = parser.parse_args(argv)
    image = np.asarray(Image.open(args.figure).convert("RGB"))
    if image.shape[:2] != (542, 1335):
        parser.error(f"{args.figure}: {image.shape[1]} x {image.shape[0]} pixels; the calibration is of the 1335 x 542 figure")
    window = f"{args.window[0]:g}-{args.window[1]:g}"
    print(f"| curve ({args.panel}, REDQ's codebase) | mean over {window} | range | pixel columns |")
    print("|---|---|---|---|")
    for name, reading in read_curves(image, COLOURS, tuple(args.window), axis=PANELS[args.panel]).items():
        print(f"| {name} | {reading['mean']:.0f} | {reading['low']:.0f}-{reading['high']:.0f} | {reading['columns']} |")


if __name__ == "__main__":
    main()
