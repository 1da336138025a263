"""Figures replace their previous version only when complete: written to a temporary file in the same folder,
flushed to the disk, then renamed (as every other output of aerobpm, io/atomic_file.hpp)."""
import os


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
    _replace(path, lambda tmp: fig.savefig(tmp, format=os.path.splitext(path)[1].lstrip(".") or "png"))


def save_text(path, text):
    def write(tmp):
        with open(tmp, "w") as f:
            f.write(text)
    _replace(path, write)
