"""Argument checks shared by the shim's modules: they raise TypeError or
ValueError naming the argument, before any C call."""
import math
import numbers

import numpy as np


def integer(name, value, low=None, high=None):
    """An int (not bool) in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, not {type(value).__name__}")
    value = int(value)
    if (low is not None and value < low) or (high is not None and value > high):
        raise ValueError(f"{name} must be in [{low}, {high if high is not None else 'inf'}], got {value}")
    return value


def fraction(name, value, low_open=False):
    """A real number in [0, 1] (or (0, 1] with low_open), as the unorm16 q = floor(x*65535 + 0.5)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, not {type(value).__name__}")
    value = float(value)
    if math.isnan(value) or value < 0.0 or value > 1.0 or (low_open and value == 0.0):
        interval = "(0, 1]" if low_open else "[0, 1]"
        raise ValueError(f"{name} must be in {interval}, got {value}")
    q = math.floor(value * 65535.0 + 0.5)
    if low_open and q < 1:
        raise ValueError(f"{name} = {value} rounds to 0 in unorm16; the smallest is 1/65535")
    return q


def q8(name, value):
    """A real score as the Q8 integer of seq.h, floor(x * 256 + 0.5): finite, within +-2^22."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, not {type(value).__name__}")
    value = float(value)
    if not math.isfinite(value) or abs(value) > 2**22:
        raise ValueError(f"{name} must be a finite number within +-2^22, got {value}")
    return math.floor(value * 256 + 0.5)


def q8_fraction(name, value):
    """A fraction in [0, 1] as Q8 (q8): the number given is checked, not its rounding, so -0.001 and 1.001,
    which round into 0..256, are refused."""
    q = q8(name, value)
    if not 0 <= value <= 1:
        raise ValueError(f"{name} must be in [0, 1], got {value}")
    return q


def uint16_buffer(name, array, size):
    """A writable-by-C buffer: a 1-D C-contiguous, aligned and writeable numpy uint16 array of at least size
    elements (C writes uint16_t through it: a read-only array's memory may be an immutable object's, and an
    unaligned one is undefined behaviour in C)."""
    if not (isinstance(array, np.ndarray) and array.dtype == np.uint16 and array.ndim == 1
            and array.flags.c_contiguous and array.size >= size):
        raise TypeError(f"{name} must be a contiguous uint16 array of at least {size} elements")
    if not (array.flags.writeable and array.flags.aligned):
        raise ValueError(f"{name} must be a writeable, aligned array (C writes into it)")
    return array


def flag(name, value):
    """A bool (not 0 or 1, nor numpy's bool_)."""
    if not isinstance(value, bool):
        raise TypeError(f"{name} must be a bool, not {type(value).__name__}")
    return value


def choice(name, value, options):
    if value not in options:
        raise ValueError(f"{name} must be one of {sorted(options)}, got {value!r}")
    return options[value]
