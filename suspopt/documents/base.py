"""What every document model shares: open to keys a newer suspopt adds, read with a
size cap and a nesting guard, refused in one line naming the file, the key and why."""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path
from typing import Optional

from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import InputError

MAX_JSON_BYTES = 256 << 20          # a full-vehicle report_data.json is about 1 MB
Num = Optional[float]               # null where a value is undefined (JSON has no NaN)


class Document(BaseModel):
    """A JSON document's part: types are checked; extra keys are kept (both formats
    are open). Fields are declared in the order they are written."""
    model_config = ConfigDict(extra="allow", validate_by_name=True, validate_by_alias=True,
                              validate_assignment=True)

    def dump(self) -> dict:
        """JSON-ready: the keys as written (aliases), NaN and infinities as null."""
        return finite(self.model_dump(by_alias=True))


def finite(node):
    """JSON has no NaN or infinity: an undefined number is null."""
    if isinstance(node, dict):
        return {k: finite(v) for k, v in node.items()}
    if isinstance(node, (list, tuple)):
        return [finite(v) for v in node]
    if isinstance(node, float) and not math.isfinite(node):
        return None
    return node


def read_json(path: Path, limit: int = MAX_JSON_BYTES, key: str | None = None):
    """The JSON document in ``path`` (a regular file, at most ``limit`` bytes), or one
    InputError: unreadable, not JSON, nested too deep."""
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):
            raise InputError("is not a regular file", file=str(path), key=key)
        if st.st_size > limit:
            raise InputError(f"is {st.st_size} bytes, over the limit of {limit}",
                             file=str(path), key=key)
        with open(path, "rb") as f:
            blob = f.read(limit + 1)
        return json.loads(blob)
    except InputError:
        raise
    except RecursionError:
        raise InputError("is not a readable document: JSON nested too deep",
                         file=str(path), key=key) from None
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise InputError(f"is not JSON ({str(err).splitlines()[0][:120]})",
                         file=str(path), key=key) from None
    except OSError as err:
        raise InputError(f"cannot be read: {err.strerror or err}", file=str(path),
                         key=key) from None


def parse(model: type[Document], doc, file, at: str | None = None) -> Document:
    """``doc`` as ``model``, or one InputError naming ``file`` and the first bad key
    (under ``at``: the document's part that ``doc`` is)."""
    if not isinstance(doc, dict):
        raise InputError("is not a JSON object", file=str(file), key=at)
    try:
        return model.model_validate(doc)
    except ValidationError as err:
        e = err.errors()[0]
        key = ".".join(str(p) for p in ((at,) if at else ()) + tuple(e["loc"])) or None
        why = e["msg"].removeprefix("Value error, ")
        raise InputError(f"not a suspopt result ({why})", file=str(file), key=key) from None
    except RecursionError:
        raise InputError("not a suspopt result: nested too deep", file=str(file)) from None
