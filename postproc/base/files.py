"""Writing files so that a crash never leaves half of one."""
import os
from pathlib import Path


def write_text_atomic(path, text):
    """Write to a temporary file beside path, then rename it over path (atomic on one filesystem)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
    return path
