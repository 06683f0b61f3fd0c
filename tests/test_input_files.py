"""Hostile input files, through the shared reader (suspopt.input_files) and the command.

Every case: exit code 2, one stderr line naming the file, the key and the reason, no
traceback, and the folder exactly as it was (inputs byte-identical, nothing written).
"""

import errno
import os
import re
import stat
import sys

import pytest

from conftest import HP
from suspopt.cli.main import main
from suspopt.errors import InputError
from suspopt.input_files import MAX_BYTES, load_toml, read_text

GOOD = (HP / "minicar_front.toml").read_text()
# the minicar's points as an [import] table: the TOML keeps [suspension] and [wheel]
HEAD, POINTS = GOOD.split("[hardpoints]")
CSV_ROWS = "name,x,y,z\n" + "".join(
    f"{m[1]},{m[2]},{m[3]},{m[4]}\n"
    for m in re.finditer(r"^(\w+) = \[([-\d.]+), ([-\d.]+), ([-\d.]+)\]", POINTS, re.M))


def snapshot(folder):
    """Every entry's kind and, for regular files, its bytes (never follow or open others)."""
    out = {}
    for p in sorted(folder.iterdir()):
        mode = os.lstat(p).st_mode
        out[p.name] = (stat.S_IFMT(mode), p.read_bytes() if stat.S_ISREG(mode) else None)
    return out


def kinematics(capsys, folder, toml):
    before = snapshot(folder)
    code = main(["kinematics", str(toml), "--csv", str(folder / "out.csv"), "--json",
                 str(folder / "out.json"), "--plot", str(folder / "out.png"), "--quiet"])
    err = capsys.readouterr().err
    return code, err, before == snapshot(folder)


def refused(capsys, folder, toml, pattern, named=None):
    code, err, unchanged = kinematics(capsys, folder, toml)
    assert code == 2, err
    assert unchanged                           # inputs byte-identical, nothing written
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert str(named or toml) in lines[0]
    assert re.search(pattern, lines[0]), lines[0]
    return lines[0]


def importing(tmp_path, csv_value):
    toml = tmp_path / "case.toml"
    toml.write_text(HEAD + f"[import]\ncsv = {csv_value}\n")
    return toml


def test_the_import_fixture_is_good(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text(CSV_ROWS)
    code, err, _ = kinematics(capsys, tmp_path, importing(tmp_path, '"pts.csv"'))
    assert code == 0 and err == ""


# -- the [import] CSV ---------------------------------------------------------------------

def test_csv_that_is_a_folder(capsys, tmp_path):
    (tmp_path / "pts").mkdir()
    refused(capsys, tmp_path, importing(tmp_path, '"pts"'),
            r"case\.toml: import\.csv: '.*pts': is a folder, not a file$")


def test_csv_that_is_empty(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text("")
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv"'), r"import\.csv: .*: is empty$")


def test_csv_in_latin1(capsys, tmp_path):
    (tmp_path / "pts.csv").write_bytes(("# Bügel vorn\n" + CSV_ROWS).encode("latin-1"))
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv"'),
            r"import\.csv: .*pts\.csv': not UTF-8 text \(Latin-1\?\): byte 0xfc on line 1")


def test_csv_in_utf16(capsys, tmp_path):
    (tmp_path / "pts.csv").write_bytes(CSV_ROWS.encode("utf-16"))
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv"'), r"not UTF-8 text \(UTF-16\?\)")


def test_csv_that_is_binary(capsys, tmp_path):
    (tmp_path / "pts.csv").write_bytes(b"\x7fELF\x02\x01\x01\x00\x00\x00")
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv"'), r"is a binary file, not text")


def test_csv_symlink_loop(capsys, tmp_path):
    os.symlink("b.csv", tmp_path / "a.csv")
    os.symlink("a.csv", tmp_path / "b.csv")
    refused(capsys, tmp_path, importing(tmp_path, '"a.csv"'), r"import\.csv: .*: symlink loop")


def test_csv_through_a_file_used_as_folder(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text(CSV_ROWS)
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv/more.csv"'),
            r"import\.csv: .*: a part of the path is a file, not a folder")


def test_csv_that_cannot_be_read(capsys, tmp_path, monkeypatch):
    # root reads a mode-000 file anyway: make the open itself fail as it does for a user
    (tmp_path / "pts.csv").write_text(CSV_ROWS)
    real_open = os.open

    def denied(path, *a, **k):
        if str(path).endswith("pts.csv"):
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        return real_open(path, *a, **k)

    monkeypatch.setattr(os, "open", denied)
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv"'),
            r"import\.csv: .*: cannot read: permission denied$")


@pytest.mark.parametrize("value,shown", [("0", "0"), ("1", "1"), ("true", "True"),
                                         ("2.5", "2.5"), ("[\"a.csv\"]", r"\['a.csv'\]"),
                                         ("{ file = \"a.csv\" }", r"\{'file': 'a.csv'\}")])
def test_csv_name_that_is_not_text(capsys, tmp_path, monkeypatch, value, shown):
    # csv = 0 would open file descriptor 0, standard input: nothing may read it
    def no_stdin(*a, **k):
        raise AssertionError("standard input was read")

    monkeypatch.setattr(sys, "stdin", type("NoStdin", (), {"read": no_stdin,
                                                           "fileno": lambda self: 0})())
    refused(capsys, tmp_path, importing(tmp_path, value),
            rf"case\.toml: import\.csv: must be a file name \(text\), got {shown}$")


def test_csv_name_that_is_empty(capsys, tmp_path):
    refused(capsys, tmp_path, importing(tmp_path, '""'),
            r"import\.csv: must be a file name \(text\), got an empty one$")


def test_csv_that_is_a_device(capsys, tmp_path):
    refused(capsys, tmp_path, importing(tmp_path, '"/dev/zero"'),
            r"import\.csv: '/dev/zero': is not a regular file \(a device, FIFO or socket\)$")


def test_csv_that_is_a_fifo_does_not_hang(capsys, tmp_path):
    os.mkfifo(tmp_path / "pts.csv")                # no writer: a blocking open would hang
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv"'), r"is not a regular file")


def test_csv_with_an_overlong_field(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text(CSV_ROWS + '"' + "x" * 200_000 + '",1,2,3\n')
    # a fault inside the table names the table
    refused(capsys, tmp_path, importing(tmp_path, '"pts.csv"'),
            r"pts\.csv: malformed CSV: field larger than field limit", tmp_path / "pts.csv")


# -- the hardpoint file itself ----------------------------------------------------------------

@pytest.mark.parametrize("device", ["/dev/zero"])
def test_hardpoint_file_that_is_a_device(capsys, tmp_path, device):
    code, err, unchanged = kinematics(capsys, tmp_path, device)
    assert code == 2 and err.count("\n") == 1 and unchanged
    assert f"{device}: is not a regular file" in err


def test_hardpoint_file_that_is_a_folder(capsys, tmp_path):
    (tmp_path / "case.toml").mkdir()
    refused(capsys, tmp_path, tmp_path / "case.toml", r"case\.toml: is a folder, not a file$")


def test_hardpoint_file_too_large(capsys, tmp_path):
    big = tmp_path / "case.toml"
    with open(big, "wb") as f:                     # sparse: costs no disk
        f.truncate(MAX_BYTES + 1)
    refused(capsys, tmp_path, big, r"case\.toml: larger than 20 MB: not an input file$")


def test_hardpoint_file_in_latin1(capsys, tmp_path):
    f = tmp_path / "case.toml"
    f.write_bytes(GOOD.replace('source = "', 'source = "Müller, ').encode("latin-1"))
    refused(capsys, tmp_path, f, r"case\.toml: not UTF-8 text \(Latin-1\?\): byte 0xfc on line \d+")


def test_hardpoint_file_with_a_bom_is_read(capsys, tmp_path):
    f = tmp_path / "case.toml"
    f.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert kinematics(capsys, tmp_path, f)[:2] == (0, "")


EDITS = [
    ("nested too deeply", lambda s: s.replace('side = "left"', 'side = "left"\nnotes = '
                                              + "[" * 5000 + "]" * 5000),
     r"malformed TOML: arrays or tables nested too deeply"),
    ("integer beyond any float", lambda s: s.replace("343.0", "1" + "0" * 400),
     r"wheel\.loaded_radius_mm: a 401-digit integer is not a plausible value"),
    ("integer beyond Python's conversion", lambda s: s.replace("343.0", "1" * 5000),
     r"malformed TOML: Exceeds the limit \(4300 digits\)"),
    ("huge integer coordinate", lambda s: s.replace("[2843.9, -231.5, -197.1]",
                                                    "[2843, -231, " + "9" * 40 + "]"),
     r"hardpoints\.lca_front: coordinate 1e\+40 is not plausible: a hardpoint lies within "
     r"100 m of the origin"),
    ("huge integer coordinate in list", lambda s: s.replace("[2843.9, -231.5, -197.1]",
                                                            "[2843, -231, " + "9" * 320 + "]"),
     r"hardpoints\.lca_front\[2\]: a 320-digit integer is not a plausible value"),
    ("coordinate 1e300", lambda s: s.replace("[2843.9, -231.5, -197.1]", "[2843.9, -231.5, 1e300]"),
     r"hardpoints\.lca_front: coordinate 1e\+300 is not plausible"),
    ("radius 1e400 (inf)", lambda s: s.replace("343.0", "1e400"),
     r"wheel\.loaded_radius_mm: must be a finite number"),
    ("radius 1e308", lambda s: s.replace("343.0", "1e308"),
     r"wheel\.loaded_radius_mm: 1e\+308 is not plausible for a loaded tyre radius"),
    ("spring rate 1e308", lambda s: s + "\n[spring]\nrate_N_per_mm = 1e308\n",
     r"spring\.rate_N_per_mm: 1e\+308 is not plausible for a coil-spring rate"),
    ("tyre rate as text", lambda s: s.replace("200.0", '"200"'),
     r"wheel\.tyre_rate_N_per_mm: '200' is text, not a number"),
    ("radius 1000 mm", lambda s: s.replace("343.0", "1000.0"),
     r"wheel\.loaded_radius_mm: 1000 is not plausible for a loaded tyre radius \(mm\): "
     r"expected 100 to 800"),
    ("radius as text", lambda s: s.replace("343.0", '"343.0"'),
     r"wheel\.loaded_radius_mm: '343\.0' is text, not a number"),
    ("radius as boolean", lambda s: s.replace("343.0", "true"),
     r"wheel\.loaded_radius_mm: true is not a number"),
    ("radius as list", lambda s: s.replace("343.0", "[343.0]"),
     r"wheel\.loaded_radius_mm: expected a number, got a list"),
    ("wheelbase 1e308", lambda s: s.replace("wheelbase_mm = 2350.0", "wheelbase_mm = 1e308"),
     r"vehicle\.wheelbase_mm: 1e\+308 is not plausible for a wheelbase"),
    ("spring rate inf", lambda s: s + "\n[spring]\nrate_N_per_mm = inf\n",
     r"spring\.rate_N_per_mm: must be a finite number"),
    ("spring rate nan", lambda s: s + "\n[spring]\nrate_N_per_mm = nan\n",
     r"spring\.rate_N_per_mm: must be a finite number"),
    ("spring rate in N/m", lambda s: s + "\n[spring]\nrate_N_per_mm = 32900.0\n",
     r"spring\.rate_N_per_mm: 32900 is not plausible for a coil-spring rate .*in N/m\?"),
    ("c-factor 1e308", lambda s: s.replace("= 53.0", "= 1e308"),
     r"vehicle\.c_factor_mm_per_rev: 1e\+308 is not plausible"),
    ("cg height in metres", lambda s: s.replace("= 350.0", "= 0.35"),
     r"vehicle\.cg_height_mm: 0\.35 is not plausible .*in metres\?"),
]


@pytest.mark.parametrize("name,edit,pattern", EDITS, ids=[e[0] for e in EDITS])
def test_hostile_values(capsys, tmp_path, name, edit, pattern):
    f = tmp_path / "case.toml"
    f.write_text(edit(GOOD))
    refused(capsys, tmp_path, f, pattern)


# -- the reader on its own: what every other command inherits -------------------------------

def test_reader_names_where_the_path_was_given(tmp_path):
    with pytest.raises(InputError) as info:
        read_text(tmp_path / "nope.csv", file="study.toml", key="targets.curve")
    err = info.value
    assert (err.file, err.key) == ("study.toml", "targets.curve")
    assert str(err) == f"study.toml: targets.curve: '{tmp_path / 'nope.csv'}': file not found"
    with pytest.raises(InputError) as info:
        read_text(tmp_path / "nope.csv")
    assert str(info.value) == f"{tmp_path / 'nope.csv'}: file not found"


def test_reader_refuses_file_descriptors_and_bytes():
    for bad in (0, 2, b"/etc/hostname", None, 1.5):
        with pytest.raises(InputError, match=r"must be a file name \(text\)"):
            read_text(bad, file="x.toml", key="csv")


def test_reader_caps_what_it_reads(tmp_path):
    f = tmp_path / "a.csv"
    f.write_text("x" * 101)
    with pytest.raises(InputError, match="larger than 0.0001 MB"):
        read_text(f, max_bytes=100)
    assert read_text(f, max_bytes=101) == "x" * 101


def test_load_toml_gives_the_document(tmp_path):
    f = tmp_path / "a.toml"
    f.write_text('a = 1\n[b]\nc = [1.5, "x"]\n')
    assert load_toml(f) == {"a": 1, "b": {"c": [1.5, "x"]}}
