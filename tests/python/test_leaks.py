"""No leaks over 1,000 calls: Python's allocations (tracemalloc), the process's resident size (the C++ side) and
the reference counts of the objects the arrays keep alive come back to where they were."""
import gc
import sys
import tracemalloc

import pytest

import aerobpm

CALLS = 1000


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def growth(fn):
    """(Python bytes, resident bytes) gained over CALLS calls of fn, after CALLS / 10 calls to warm up."""
    for _ in range(CALLS // 10):
        fn()
    gc.collect()
    tracemalloc.start()
    before_py, before_rss = tracemalloc.get_traced_memory()[0], resident_bytes()
    for _ in range(CALLS):
        fn()
    gc.collect()
    after_py = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    return after_py - before_py, resident_bytes() - before_rss


@pytest.fixture(scope="module")
def curve(specimen300):
    return aerobpm.compress(specimen300, None, {"compression": {"max_strain": 0.02, "punch_speed_mm_s": 8000.0}}).curve


def test_views_keep_their_owner_alive_and_release_it(specimen300):
    refs = sys.getrefcount(specimen300)
    views = [specimen300.positions for _ in range(CALLS)]
    assert sys.getrefcount(specimen300) == refs + CALLS
    del views
    assert sys.getrefcount(specimen300) == refs


@pytest.mark.parametrize("name", ["views", "configs", "distance", "errors", "load"])
def test_no_growth(name, specimen300, curve, tmp_path):
    specimen300.save(tmp_path / "s.h5")

    def errors():
        try:
            aerobpm.Model({"model": {"colour": 1}})
        except aerobpm.ConfigError:
            pass

    calls = {
        "views": lambda: (specimen300.positions, specimen300.bonds, specimen300.stats, curve.strain, curve.branch),
        "configs": lambda: (aerobpm.Model({"model": {"bond_youngs_modulus_MPa": 90.0}}),
                            aerobpm.Compression({"compression": {"max_strain": 0.1}})),
        "distance": lambda: aerobpm.distance(curve, curve),
        "errors": errors,
        "load": lambda: aerobpm.load_specimen(tmp_path / "s.h5").positions,
    }
    python_bytes, resident = growth(calls[name])
    assert python_bytes < 64 * 1024, f"{name}: Python allocations grew by {python_bytes} bytes over {CALLS} calls"
    assert resident < 4 * 1024 * 1024, f"{name}: the resident size grew by {resident} bytes over {CALLS} calls"
