"""The SAE J211-1 CFC filter of the 1-D independent generator (tests/independent/gen.py),
loaded by path so that the two generators' modules do not shadow each other."""
import importlib.util
import os

_PATH = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "independent", "gen.py")
_spec = importlib.util.spec_from_file_location("independent_gen", _PATH)
_mod = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_mod)

cfc_filter = _mod.cfc_filter
