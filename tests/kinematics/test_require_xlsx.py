"""The XLSX writer is looked for before any work, without importing it (the import is
paid when the workbook is written), and its absence is one line naming the key."""

import sys

import pytest

from suspopt.errors import InputError
from suspopt.kinematics.kc_tables import require_xlsx


def test_found_without_being_imported(monkeypatch):
    monkeypatch.delitem(sys.modules, "openpyxl", raising=False)
    require_xlsx()
    assert "openpyxl" not in sys.modules


def test_missing_is_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "openpyxl", None)      # as if not installed
    with pytest.raises(InputError, match="needs openpyxl") as err:
        require_xlsx()
    assert err.value.key == "out"
