"""What every figure shares: how it is saved."""

import os

def save(fig, path):
    """Writes the figure next to `path` and renames it into place, so no reader sees half a PNG."""
    tmp = path.with_name(path.name + f".tmp.{os.getpid()}")
    try:
        fig.savefig(tmp, format="png", dpi=150)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


