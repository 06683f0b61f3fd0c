"""Reporting never crashes after the work is done: names are text, terminals may not
speak UTF-8, and the reader of stdout may stop early."""

import json
import os
import subprocess
import sys

from conftest import HP
from suspopt.cli.main import main

NAME = r"Evil [/] [bold]x[/bold] $\frac$ 50% {name}"


def hostile_name(tmp_path):
    text = (HP / "minicar_front.toml").read_text()
    start = text.index("\nname = ") + 1
    end = text.index("\n", start)
    f = tmp_path / "in.toml"
    f.write_text(text[:start] + f"name = '{NAME}'" + text[end:])       # TOML literal string
    return f


def run(*argv, **env):
    return subprocess.run([sys.executable, "-m", "suspopt.cli", *map(str, argv)],
                          capture_output=True, env={**os.environ, **env})


def test_markup_and_mathtext_in_the_name_are_shown_literally(capsys, tmp_path):
    f = hostile_name(tmp_path)
    svg = tmp_path / "k.svg"
    code = main(["kinematics", str(f), "--travel", "0:10:10", "--plot", str(svg)])
    cap = capsys.readouterr()
    assert code == 0 and cap.err == ""
    assert f"{NAME} (left corner)" in cap.out
    # matplotlib's SVG keeps each text's string in a comment: the title as written
    assert f"<!-- {NAME} — left corner -->" in svg.read_text()


def test_ascii_terminal(tmp_path):
    out = run("kinematics", HP / "minicar_front.toml", "--travel", "0",
              PYTHONIOENCODING="ascii", LANG="C", LC_ALL="C")
    assert out.returncode == 0 and out.stderr == b""
    text = out.stdout.decode("ascii")
    assert "?track" in text and "(left corner) ? design position" in text


def test_ascii_terminal_error_line(tmp_path):
    out = run("kinematics", tmp_path / "Δ.toml", PYTHONIOENCODING="ascii", LANG="C", LC_ALL="C")
    err = out.stderr.decode("ascii")
    assert out.returncode == 2 and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and "\\u0394.toml: file not found" in err


def test_reader_closing_the_pipe_early(tmp_path):
    js = tmp_path / "k.json"
    r, w = os.pipe()
    os.close(r)                        # like `| head -c 10` after its ten bytes
    try:
        out = subprocess.run([sys.executable, "-m", "suspopt.cli", "kinematics",
                              str(HP / "minicar_front.toml"), "--travel", "-50:50:5",
                              "--json", str(js)], stdout=w, stderr=subprocess.PIPE)
    finally:
        os.close(w)
    assert out.stderr == b"" and out.returncode == 141      # as a filter killed by SIGPIPE
    assert json.loads(js.read_text())["position"] == "design"   # committed before printing
    assert os.listdir(tmp_path) == ["k.json"]
