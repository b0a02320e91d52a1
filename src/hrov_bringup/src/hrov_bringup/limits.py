"""Physical bounds of user input, mirrored from the one source hrov_common/limits.h.

The C++ header holds one `constexpr double kName = value;` per bound; this module reads
those lines (so the two cannot drift) and exposes them as LIMITS['kName'] and as module
attributes (AREA_HALF_WIDTH_M, ...). It also holds the checks the Python tools share:
range_error() words an error exactly as the C++ rangeError() does, and load_yaml() refuses
duplicate keys (PyYAML keeps the last one silently) and files above the size cap.
"""
import math
import os
import re

import yaml

_CONST = re.compile(r'^\s*constexpr\s+double\s+(k\w+)\s*=\s*([-+0-9.eE]+)\s*;', re.M)


def _header_path():
    here = os.path.dirname(os.path.abspath(__file__))
    src = os.path.join(here, '..', '..', '..', 'hrov_common', 'include', 'hrov_common', 'limits.h')
    if os.path.isfile(src):
        return os.path.normpath(src)
    import rospkg
    return os.path.join(rospkg.RosPack().get_path('hrov_common'), 'include', 'hrov_common', 'limits.h')


def _read():
    with open(_header_path()) as f:
        found = {k: float(v) for k, v in _CONST.findall(f.read())}
    if not found:
        raise RuntimeError('no bounds found in %s' % _header_path())
    return found


LIMITS = _read()
AREA_HALF_WIDTH_M = LIMITS['kAreaHalfWidthM']
DEPTH_RATING_M = LIMITS['kDepthRatingM']
VEHICLE_MAX_SPEED_M_S = LIMITS['kVehicleMaxSpeedMS']
MAX_DURATION_S = LIMITS['kMaxDurationS']
MAX_CURRENT_M_S = LIMITS['kMaxCurrentMS']
MAX_REAL_TIME_FACTOR = LIMITS['kMaxRealTimeFactor']
MAX_INPUT_FILE_BYTES = int(LIMITS['kMaxInputFileBytes'])
MAX_REPORTED_ERRORS = int(LIMITS['kMaxReportedErrors'])


def _g(v):
    return '%g' % v


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def range_error(field, v, lo, hi, unit='', lo_open=False):
    """None when v is a finite number in [lo, hi] ((lo, hi] with lo_open), else the error
    "FIELD = V is outside [LO, HI] UNIT", as hrov::limits::rangeError words it."""
    if not is_number(v):
        return '%s = %r is not a number' % (field, v)
    if math.isfinite(v) and (v > lo if lo_open else v >= lo) and v <= hi:
        return None
    if not math.isfinite(v):
        return '%s = %s is not finite' % (field, _g(v))
    return '%s = %s is outside %s%s, %s]%s' % (field, _g(v), '(' if lo_open else '[', _g(lo), _g(hi),
                                               ' ' + unit if unit else '')


class DuplicateKeyError(yaml.YAMLError):
    pass


class _UniqueKeyLoader(yaml.SafeLoader):
    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.get(key)
            except TypeError:  # an unhashable key: let PyYAML report it
                continue
            if first is not None:
                raise DuplicateKeyError('duplicate key %r (line %d), first at line %d'
                                        % (key, key_node.start_mark.line + 1, first))
            seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _UniqueKeyLoader.construct_mapping)


def load_yaml_text(text):
    """yaml.safe_load that refuses duplicate keys (DuplicateKeyError, a yaml.YAMLError)."""
    return yaml.load(text, Loader=_UniqueKeyLoader)


def load_yaml(path, max_bytes=MAX_INPUT_FILE_BYTES):
    """Loads a YAML file refusing duplicate keys and files above max_bytes. Raises OSError
    (unreadable), ValueError (too large) or yaml.YAMLError."""
    with open(path, 'rb') as f:
        data = f.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise ValueError('%s is larger than %d bytes' % (path, max_bytes))
    return load_yaml_text(data.decode('utf-8', errors='replace'))
