"""The C library's math functions (format.md 0, "Functions").

API: sin, cos, atan2, hypot, log2, sqrt, fabs (doubles -> double), the glibc results.
math.sin/cos/atan2/log2 call libm directly for finite arguments (sqrt and fabs are exact
in both); math.hypot does NOT, so hypot goes through ctypes.
"""
import ctypes
import ctypes.util
import math

_libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
_libm.hypot.restype = ctypes.c_double
_libm.hypot.argtypes = (ctypes.c_double, ctypes.c_double)
hypot = _libm.hypot

sin = math.sin
cos = math.cos
atan2 = math.atan2
log2 = math.log2
sqrt = math.sqrt
fabs = math.fabs
