import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # tests also run from a plain checkout
    sys.path.insert(0, str(ROOT))


def pytest_collection_modifyitems(config, items):
    # markers (pyproject): asp for the encodings on fixture facts, cli for tests that run
    # the vxp command in a subprocess; -m "not cli and not slow" is the quick in-process set
    import inspect

    import pytest

    for item in items:
        if "tests/asp/" in item.nodeid or item.nodeid.startswith("asp/"):
            item.add_marker(pytest.mark.asp)
        fn = getattr(item, "function", None)
        try:
            src = inspect.getsource(fn) if fn else ""
        except (OSError, TypeError):
            src = ""
        if "vxp(" in src or "subprocess" in src or "fuzz" in item.nodeid:
            item.add_marker(pytest.mark.cli)
