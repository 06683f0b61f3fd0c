"""Input files the shared reader (suspopt.input_files) refuses, through the command and
on their own: what kind of file, its size, its encoding, an [import] CSV.

Every case: exit code 2, one stderr line naming the file, the key and the reason, no
traceback, and the folder exactly as it was (inputs byte-identical, nothing written).
"""

import errno
import os
import re
import sys

import pytest

from conftest import kinematics_argv, old_corner_text, refused, run_kinematics
from suspopt.errors import InputError
from suspopt.input_files import MAX_BYTES, load_toml, read_text

GOOD = old_corner_text("minicar_front.toml")   # with the [vehicle] table old files have
# the minicar's points as an [import] table: the TOML keeps [suspension] and [wheel]
HEAD, POINTS = GOOD.split("[hardpoints]")
CSV_ROWS = "name,x,y,z\n" + "".join(
    f"{m[1]},{m[2]},{m[3]},{m[4]}\n"
    for m in re.finditer(r"^(\w+) = \[([-\d.]+), ([-\d.]+), ([-\d.]+)\]", POINTS, re.M))


def importing(tmp_path, csv_value):
    toml = tmp_path / "case.toml"
    toml.write_text(HEAD + f"[import]\ncsv = {csv_value}\n")
    return toml


def test_the_import_fixture_is_good(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text(CSV_ROWS)
    code, err, _ = run_kinematics(capsys, tmp_path, importing(tmp_path, '"pts.csv"'))
    assert code == 0 and err == ""


# -- the [import] CSV ---------------------------------------------------------------------

def test_csv_that_is_a_folder(capsys, tmp_path):
    (tmp_path / "pts").mkdir()
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts"'), tmp_path),
            r"case\.toml: import\.csv: '.*pts': is a folder, not a file$",
            named=tmp_path / "case.toml")


def test_csv_that_is_empty(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text("")
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv"'), tmp_path),
            r"import\.csv: .*: is empty$", named=tmp_path / "case.toml")


def test_csv_in_latin1(capsys, tmp_path):
    (tmp_path / "pts.csv").write_bytes(("# Bügel vorn\n" + CSV_ROWS).encode("latin-1"))
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv"'), tmp_path),
            r"import\.csv: .*pts\.csv': not UTF-8 text \(Latin-1\?\): byte 0xfc on line 1",
            named=tmp_path / "case.toml")


def test_csv_in_utf16(capsys, tmp_path):
    (tmp_path / "pts.csv").write_bytes(CSV_ROWS.encode("utf-16"))
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv"'), tmp_path),
            r"not UTF-8 text \(UTF-16\?\)", named=tmp_path / "case.toml")


def test_csv_that_is_binary(capsys, tmp_path):
    (tmp_path / "pts.csv").write_bytes(b"\x7fELF\x02\x01\x01\x00\x00\x00")
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv"'), tmp_path),
            r"is a binary file, not text", named=tmp_path / "case.toml")


def test_csv_symlink_loop(capsys, tmp_path):
    os.symlink("b.csv", tmp_path / "a.csv")
    os.symlink("a.csv", tmp_path / "b.csv")
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"a.csv"'), tmp_path),
            r"import\.csv: .*: symlink loop", named=tmp_path / "case.toml")


def test_csv_through_a_file_used_as_folder(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text(CSV_ROWS)
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv/more.csv"'), tmp_path),
            r"import\.csv: .*: a part of the path is a file, not a folder",
            named=tmp_path / "case.toml")


def test_csv_that_cannot_be_read(capsys, tmp_path, monkeypatch):
    # root reads a mode-000 file anyway: make the open itself fail as it does for a user
    (tmp_path / "pts.csv").write_text(CSV_ROWS)
    real_open = os.open

    def denied(path, *a, **k):
        if str(path).endswith("pts.csv"):
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        return real_open(path, *a, **k)

    monkeypatch.setattr(os, "open", denied)
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv"'), tmp_path),
            r"import\.csv: .*: cannot read: permission denied$", named=tmp_path / "case.toml")


@pytest.mark.parametrize("value,shown", [("0", "0"), ("1", "1"), ("true", "True"),
                                         ("2.5", "2.5"), ("[\"a.csv\"]", r"\['a.csv'\]"),
                                         ("{ file = \"a.csv\" }", r"\{'file': 'a.csv'\}")])
def test_csv_name_that_is_not_text(capsys, tmp_path, monkeypatch, value, shown):
    # csv = 0 would open file descriptor 0, standard input: nothing may read it
    def no_stdin(*a, **k):
        raise AssertionError("standard input was read")

    monkeypatch.setattr(sys, "stdin", type("NoStdin", (), {"read": no_stdin,
                                                           "fileno": lambda self: 0})())
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, value), tmp_path),
            rf"case\.toml: import\.csv: must be a file name \(text\), got {shown}$",
            named=tmp_path / "case.toml")


def test_csv_name_that_is_empty(capsys, tmp_path):
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '""'), tmp_path),
            r"import\.csv: must be a file name \(text\), got an empty one$",
            named=tmp_path / "case.toml")


def test_csv_that_is_a_device(capsys, tmp_path):
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"/dev/zero"'), tmp_path),
            r"import\.csv: '/dev/zero': is not a regular file \(a device, FIFO or socket\)$",
            named=tmp_path / "case.toml")


def test_csv_that_is_a_fifo_does_not_hang(capsys, tmp_path):
    os.mkfifo(tmp_path / "pts.csv")                # no writer: a blocking open would hang
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv"'), tmp_path),
            r"is not a regular file", named=tmp_path / "case.toml")


def test_csv_with_an_overlong_field(capsys, tmp_path):
    (tmp_path / "pts.csv").write_text(CSV_ROWS + '"' + "x" * 200_000 + '",1,2,3\n')
    # a fault inside the table names the table
    refused(capsys, tmp_path, kinematics_argv(importing(tmp_path, '"pts.csv"'), tmp_path),
            r"pts\.csv: malformed CSV: field larger than field limit", named=tmp_path / "pts.csv")


# -- the hardpoint file itself ----------------------------------------------------------------

@pytest.mark.parametrize("device", ["/dev/zero"])
def test_hardpoint_file_that_is_a_device(capsys, tmp_path, device):
    code, err, written = run_kinematics(capsys, tmp_path, device)
    assert code == 2 and err.count("\n") == 1 and written == []
    assert f"{device}: is not a regular file" in err


def test_hardpoint_file_that_is_a_folder(capsys, tmp_path):
    (tmp_path / "case.toml").mkdir()
    refused(capsys, tmp_path, kinematics_argv(tmp_path / "case.toml", tmp_path),
            r"case\.toml: is a folder, not a file$", named=tmp_path / "case.toml")


def test_hardpoint_file_too_large(capsys, tmp_path):
    big = tmp_path / "case.toml"
    with open(big, "wb") as f:                     # sparse: costs no disk
        f.truncate(MAX_BYTES + 1)
    refused(capsys, tmp_path, kinematics_argv(big, tmp_path),
            r"case\.toml: larger than 20 MB: not an input file$", named=big)


def test_hardpoint_file_in_latin1(capsys, tmp_path):
    f = tmp_path / "case.toml"
    f.write_bytes(GOOD.replace('source = "', 'source = "Müller, ').encode("latin-1"))
    refused(capsys, tmp_path, kinematics_argv(f, tmp_path),
            r"case\.toml: not UTF-8 text \(Latin-1\?\): byte 0xfc on line \d+", named=f)


def test_hardpoint_file_with_a_bom_is_read(capsys, tmp_path):
    f = tmp_path / "case.toml"
    f.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    assert run_kinematics(capsys, tmp_path, f)[:2] == (0, "")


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
