"""experiments/hopper_125k/read_droq_figure.py: a curve drawn at a known return in the figure's calibrated axis is
read back at that return, and only inside the window asked for."""

from pathlib import Path

import numpy as np
import pytest

from tests.conftest import load_script

SCRIPT = Path(__file__).resolve().parents[1] / "experiments" / "hopper_125k" / "read_droq_figure.py"


@pytest.fixture(scope="module")
def reader():
    return load_script(SCRIPT, "read_droq_figure")


def row_of(reader, value: float) -> int:
    return round(reader.Y_ZERO - value / 1000 * reader.PX_PER_1000)


def column_of(reader, steps: float) -> int:
    return round(reader.X_ZERO + steps / 1e5 * reader.PX_PER_100K)


def test_a_curve_is_read_at_its_return_inside_the_window_only(reader):
    image = np.full((542, 1335, 3), 230, dtype=np.uint8)  # the panel's background
    inside, outside = column_of(reader, 115_000), column_of(reader, 110_000)
    image[row_of(reader, 3000) - 1 : row_of(reader, 3000) + 2, inside:] = reader.COLOURS["SAC"]  # SAC at 3000 from 115K
    image[row_of(reader, 1000) - 1 : row_of(reader, 1000) + 2, :outside] = reader.COLOURS["REDQ"]  # REDQ before 110K only
    found = reader.read_curves(image, reader.COLOURS, (115_000, 125_000))
    assert set(found) == {"SAC"}
    assert found["SAC"]["mean"] == pytest.approx(3000, abs=1000 / reader.PX_PER_1000)  # within one pixel row
    assert found["SAC"]["columns"] == column_of(reader, 125_000) - inside + 1


def test_a_figure_of_another_size_is_refused(reader, tmp_path, capsys):
    from PIL import Image

    Image.fromarray(np.zeros((100, 200, 3), dtype=np.uint8)).save(tmp_path / "other.png")
    with pytest.raises(SystemExit):
        reader.main([str(tmp_path / "other.png")])
    assert "the calibration is of the 1335 x 542 figure" in capsys.readouterr().err


@pytest.mark.parametrize("panel", ["Walker2d-v2", "Ant-v2"])
def test_a_curve_in_another_panel_is_read_through_that_panels_axis(reader, panel):
    y_zero, px_per_1000, x_zero, px_per_100k = reader.PANELS[panel]
    image = np.full((542, 1335, 3), 230, dtype=np.uint8)
    row = round(y_zero - 2500 / 1000 * px_per_1000)
    first = round(x_zero + 110_000 / 1e5 * px_per_100k)
    image[row - 1 : row + 2, first : first + 30] = reader.COLOURS["DroQ"]  # DroQ at 2500 from 110K to past 125K
    found = reader.read_curves(image, reader.COLOURS, (115_000, 125_000), axis=reader.PANELS[panel])
    assert set(found) == {"DroQ"} and abs(found["DroQ"]["mean"] - 2500) <= 1000 / px_per_1000  # within one pixel row
