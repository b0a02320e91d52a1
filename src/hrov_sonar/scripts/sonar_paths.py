"""Locates the hrov_sonar C++ executables for the Python tools and tests."""
import os


def find_executable(name):
    """Returns the path of devel/lib/hrov_sonar/NAME (or installed equivalent).

    Search order: $HROV_SONAR_BIN_DIR, the directory of this file (installed scripts sit next
    to the executables), <workspace>/devel/lib/hrov_sonar relative to this file (symlinks
    kept or resolved), and lib/hrov_sonar under every $CMAKE_PREFIX_PATH entry.
    Raises FileNotFoundError naming the places searched.
    """
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = []
    if os.environ.get("HROV_SONAR_BIN_DIR"):
        candidates.append(os.environ["HROV_SONAR_BIN_DIR"])
    candidates.append(here)
    for base in (here, os.path.dirname(os.path.realpath(__file__))):
        ws = os.path.dirname(os.path.dirname(os.path.dirname(base)))  # scripts->pkg->src->ws
        candidates.append(os.path.join(ws, "devel", "lib", "hrov_sonar"))
    for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        if prefix:
            candidates.append(os.path.join(prefix, "lib", "hrov_sonar"))
    for d in candidates:
        p = os.path.join(d, name)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            return p
    raise FileNotFoundError("%s not found (build the workspace, or set HROV_SONAR_BIN_DIR); "
                            "searched: %s" % (name, ", ".join(candidates)))
