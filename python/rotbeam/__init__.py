"""rotbeam: dynamics and vibration control of a flexible beam on a rotating hub, from Python.

A NumPy interface to the shared C library librotbeam (loaded with ctypes: no compiler is
needed). The same model keys, the same analyses and the same numbers as the ``rotbeam`` CLI:

    import rotbeam
    m = rotbeam.Model({'motion.speed': 3})            # Table 1 beam, 3 rad/s
    print(rotbeam.modes(m, speeds=[0, 1, 3]).frequency)  # (speeds x modes) [rad/s]

Model, keys         the model (INI file and/or 'section.key' values) and the key table
modes               natural frequencies against hub speed (Campbell sweep), mode shapes
crossings           where the branches meet the lines omega = n Omega (harmonics)
elastodyn           ElastoDyn blade mode-shape polynomials; polyfit_shape, the fit itself
simulate            time-domain response (spin-up, torque, pluck, control)
stability           closed-loop eigenvalues and verdict; largest_g3
locus               root locus against one model key, with the stability boundaries
linearize           the open-loop plant A, B, C, D (scipy.signal.StateSpace(*plant))
freqresp, reduce    frequency response (open, ideal or digital closed loop); modal reduced plant
tune                controller gains that maximise the closed-loop damping
Error, ModelError   exceptions carrying the library's status and message

See docs/python.md. The library is found through ROTBEAM_LIBRARY (a build tree), then where it
was installed; rotbeam.library_path says which file was loaded.
"""
from . import _lib
from .control import Plant, Stability, TuneResult, largest_g3, linearize, stability, tune
from .design import FrequencyResponse, freqresp, reduce
from .elastodyn import ElastoDynShapes, ModePolynomial, elastodyn, polyfit_shape
from .errors import (CancelledError, Error, FileError, InvalidArgumentError, LinearAlgebraError,
                     ModelError, NoConvergenceError, NonFiniteError, OutOfMemoryError,
                     ParseError, RangeError, SingularError, SolverError, UnknownKeyError,
                     UnsupportedError)
from .locus import Locus, LocusCrossing, locus
from .model import KeyInfo, Model, keys
from .modes import Crossings, Modes, crossings, modes
from .simulate import STOP_REASONS, SimulationResult, simulate

LibraryNotFound = _lib.LibraryNotFound
library_path = _lib.library_path
__version__ = _lib.text(_lib.rb_version())

__all__ = ["Model", "keys", "KeyInfo", "modes", "Modes", "crossings", "Crossings",
           "elastodyn", "ElastoDynShapes", "ModePolynomial", "polyfit_shape", "simulate",
           "SimulationResult", "stability", "Stability", "largest_g3", "locus", "Locus",
           "LocusCrossing", "linearize", "Plant", "tune", "TuneResult",
           "freqresp", "FrequencyResponse", "reduce", "STOP_REASONS",
           "Error", "ModelError", "OutOfMemoryError", "InvalidArgumentError", "RangeError",
           "ParseError", "UnknownKeyError", "FileError", "LinearAlgebraError",
           "NoConvergenceError", "UnsupportedError", "CancelledError", "SolverError",
           "NonFiniteError", "SingularError", "LibraryNotFound", "library_path", "__version__"]
