"""The kinematics --plot sheet says which curve is which (issue 22: with --roll and
--travel it drew 17 unlabelled curves)."""

from conftest import HP
from suspopt.cli.main import main


def _sheet(tmp_path, *ranges):
    svg = tmp_path / "k.svg"
    assert main(["kinematics", str(HP / "minicar_front.toml"), *ranges, "--plot", str(svg),
                 "--quiet"]) == 0
    return svg.read_text()


def test_many_curves_of_one_input_get_a_colour_bar(tmp_path):
    text = _sheet(tmp_path, "--travel", "-40:40:10", "--roll", "-4:4:0.5")   # 17 rolls
    assert "body roll [deg] (+ left up)" in text          # the colour bar's label


def test_few_curves_get_a_legend_and_many_of_two_inputs_one_below(tmp_path):
    few = _sheet(tmp_path, "--travel", "-40:40:10", "--roll", "-2:2:2")
    assert "roll_deg -2" in few and "roll_deg 2" in few
    two = _sheet(tmp_path, "--travel", "-40:40:10", "--roll", "-2:2:2", "--rack", "-10:10:5")
    assert "rack_mm -10, roll_deg -2" in two and "rack_mm 10, roll_deg 2" in two
