"""The low-level layer matches the C library: the ctypes structures have the C compiler's
sizes and offsets (tests/abi_layout.c), and every declared function survives NULL pointers
and zeros for all its arguments (the project's rule: every public C function is NULL-safe)."""
import ctypes
import os
import subprocess
import sys

import pytest

from rotbeam import _lib


def c_layout():
    exe = os.environ.get("ROTBEAM_ABI_LAYOUT")
    if not exe:
        pytest.fail("ROTBEAM_ABI_LAYOUT is not set: run the suite through ctest")
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    return [line.split() for line in out.splitlines()]


def test_structures_match_the_c_layout():
    checked = 0
    for row in c_layout():
        if row[0].startswith("RB_"):
            value = {"RB_ERROR_MESSAGE_SIZE": _lib.ERROR_MESSAGE_SIZE,
                     "RB_TUNE_MAX_GAINS": _lib.TUNE_MAX_GAINS,
                     "RB_POLY_TERMS": _lib.POLY_TERMS}[row[0]]
            assert value == int(row[1]), row[0]
        elif len(row) == 2:
            cls = getattr(_lib, row[0])
            assert ctypes.sizeof(cls) == int(row[1]), f"sizeof({row[0]})"
            # every C field listed is mirrored, and nothing else
            c_fields = [r[0].split(".", 1)[1] for r in c_layout() if r[0].startswith(row[0] + ".")]
            assert [f for f, _ in cls._fields_] == c_fields, row[0]
        else:
            struct, field = row[0].split(".")
            desc = getattr(getattr(_lib, struct), field)
            assert (desc.offset, desc.size) == (int(row[1]), int(row[2])), row[0]
        checked += 1
    assert checked > 100


NULL_SCRIPT = """
import ctypes, sys
from rotbeam import _lib
for name in sorted(_lib._SIGNATURES):
    print(name, flush=True)  # the last name printed is the one that crashed
    restype, argtypes = _lib._SIGNATURES[name]
    f = _lib.lib[name]   # a fresh function object: its own argtypes
    f.restype = restype
    types, args = [], []
    for t in argtypes:
        if t in (ctypes.c_int, ctypes.c_long, ctypes.c_ulonglong, ctypes.c_double):
            types.append(t); args.append(0)
        elif t is ctypes.c_char:
            types.append(t); args.append(b'A')
        else:  # pointers, handles, arrays, callbacks: NULL
            types.append(ctypes.c_void_p); args.append(None)
    f.argtypes = types
    f(*args)
print("done")
"""


def test_null_arguments_do_not_crash():
    p = subprocess.run([sys.executable, "-c", NULL_SCRIPT], capture_output=True, text=True,
                       timeout=120)
    called = p.stdout.split()
    assert p.returncode == 0 and called[-1] == "done", \
        f"{called[-1] if called else '?'}(NULL, 0, ...) died: exit {p.returncode} {p.stderr}"
    assert len(called) == len(_lib._SIGNATURES) + 1
