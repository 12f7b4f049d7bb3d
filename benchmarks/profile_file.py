"""Reading a measured profile of 2 million rows (`make bench`): `Measured.from_csv` on a file as
a spreadsheet writes it (byte-order mark, `Distance (m);Elevation (mm)`, CR LF), against
`numpy.loadtxt` of the same numbers (the plain reader, with no header forms, no named bad
lines), in the same run."""

from __future__ import annotations

import pathlib
import tempfile

import numpy as np

import semiactive as sa
from common import timed

N_ROWS = 2_000_000


def bench():
    x = 0.01 * np.arange(N_ROWS)
    height = 5.0 * np.sin(x)
    with tempfile.TemporaryDirectory() as folder:
        path = pathlib.Path(folder) / "profile.csv"
        rows = "".join(f"{a:.2f};{b:.6f}\r\n" for a, b in zip(x, height))
        path.write_bytes(("\ufeffDistance (m);Elevation (mm)\r\n" + rows).encode())
        reader, first = timed(lambda: sa.roads.Measured.from_csv(path, speed=20.0), repeats=2)
        plain, _ = timed(lambda: np.loadtxt(path, delimiter=";", skiprows=1,
                                            encoding="utf-8-sig"), repeats=1)
    return {"name": f"Measured.from_csv of a {N_ROWS:,}-row profile (spreadsheet CSV)",
            "seconds": reader, "first_call_seconds": first,
            "numpy_loadtxt_seconds": plain, "ratio_to_numpy_loadtxt": plain / reader}
