"""Run the greenpack program from Python: an argument vector, never a shell."""
import os
import shutil
import subprocess

from ._open import open_run, open_sweep


class GreenpackError(RuntimeError):
    """The program exited non-zero; .returncode and .stderr say why (its message names the key)."""

    def __init__(self, args, returncode, stderr):
        super().__init__("greenpack exited with status %d: %s" % (returncode, stderr.strip().splitlines()[-1] if stderr.strip() else "(no message)"))
        self.args_ = args
        self.returncode = returncode
        self.stderr = stderr


def _program(greenpack):
    exe = greenpack or os.environ.get("GREENPACK") or shutil.which("greenpack")
    if not exe:
        raise FileNotFoundError("no greenpack program: put it on PATH, set GREENPACK, or pass greenpack=PATH")
    return exe


def _call(argv, accept=(0,)):
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode not in accept:
        raise GreenpackError(argv, p.returncode, p.stderr)
    return p


def _sets(sets):
    out = []
    for k, v in (sets or {}).items():
        if isinstance(v, bool):
            v = "true" if v else "false"
        elif isinstance(v, (list, tuple)):
            v = " ".join(str(e) for e in v)
        out += ["--set", "%s=%s" % (k, v)]
    return out


def run(out, config=None, sets=None, overwrite=False, greenpack=None):
    """greenpack run [CONFIG] -o OUT --set KEY=VALUE ...; returns the opened Run."""
    argv = [_program(greenpack), "run"] + ([os.fspath(config)] if config else []) + ["-o", os.fspath(out), "--quiet"] + _sets(sets)
    if overwrite:
        argv.append("--overwrite")
    _call(argv, accept=(0, 4))  # 4: finished, but not converged or not calibrated (the record says which)
    return open_run(out)


def sweep(out, config=None, sets=None, jobs=1, greenpack=None):
    """greenpack sweep [CONFIG] -o OUT --jobs JOBS --set KEY=VALUE ...; returns the opened Sweep
    (lists such as sweep.friction may be given as Python lists)."""
    argv = [_program(greenpack), "sweep"] + ([os.fspath(config)] if config else []) + ["-o", os.fspath(out), "--jobs", str(jobs), "--quiet"] + _sets(sets)
    _call(argv)  # 5, some points failed, is an error too: the same call again reruns only those
    return open_sweep(out)
