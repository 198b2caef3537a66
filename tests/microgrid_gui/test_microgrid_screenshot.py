"""`labpanel screenshot --bench microgrid`: the window drawn in a state a student reaches, mistakes in one line."""
import pytest
from PySide6.QtGui import QImage

from labpanel.app.cli import main


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_the_charging_scene_is_drawn_to_a_png(qtbot, tmp_path, capsys):
    out = tmp_path / "bench.png"
    code, stdout, err = run(["screenshot", "--bench", "microgrid", "--scene", "charging", "--out", str(out)], capsys)
    assert code == 0 and err == "" and "charging" in stdout
    image = QImage(str(out))
    assert (image.width(), image.height()) == (1500, 960)
    assert not list(tmp_path.glob("*.partial"))


@pytest.mark.parametrize("args, said", [
    (["--bench", "microgrid", "--scene", "sunset"], "the microgrid scenes are"),
    (["--bench", "microgrid", "--tab", "Oscilloscope"], "the tabs are"),
    (["--example", "dc_motor", "--scene", "charging"], "go with --bench microgrid"),
    (["--bench", "microgrid", "--example", "dc_motor"], "leave out the VI"),
])
def test_a_wrong_bench_option_is_one_line(qtbot, tmp_path, capsys, args, said):
    out = tmp_path / "x.png"
    code, _stdout, err = run(["screenshot", *args, "--out", str(out)], capsys)
    assert code == 1 and said in err and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()
