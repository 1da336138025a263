"""Figures replace their previous version only when complete: written to a temporary file in the same folder,
flushed to the disk, then renamed (as every other output of aerobpm, io/atomic_file.hpp)."""
import os
import re


def _replace(path, write):
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        write(tmp)
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def save_figure(fig, path):
    # A path may be the temporary of an output set ("fit.png.tmp123", io/atomic_file.hpp): the format is the
    # extension before it.
    ext = os.path.splitext(re.sub(r"\.tmp[0-9]+$", "", path))[1].lstrip(".")
    _replace(path, lambda tmp: fig.savefig(tmp, format=ext or "png"))


def save_text(path, text):
    def write(tmp):
        with open(tmp, "w") as f:
            f.write(text)
    _replace(path, write)
