"""greenpack in Python: open the runs and sweeps the greenpack program wrote, or run it.

    import greenpack
    s = greenpack.open_sweep("out/demo")        # the summary (a pandas DataFrame when pandas is
    s.summary["x"]                               # installed, else a numpy record array), x = mu/F_app
    r = s.point(0.002, 0.001)                    # one point, opened when asked for
    sigma = r.field("zz")                        # a numpy memmap over response.npy, with its grid
    r.tables["shells"]                           # every analysis table, by its file's stem

    r = greenpack.run(out="out/one", sets={"packing.cells": 6, "contact.friction": 0.1})

Pure Python over numpy (pandas when present). Nothing here parses a file the program did not
write, and run()/sweep() call the program with an argument vector, never through a shell.
"""
from ._open import Field, Run, Sweep, open_run, open_sweep
from ._cli import GreenpackError, run, sweep

__version__ = "0.2.0"
__all__ = ["Field", "Run", "Sweep", "open_run", "open_sweep", "run", "sweep", "GreenpackError"]
