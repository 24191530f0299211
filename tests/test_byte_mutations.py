"""Random byte mutations of valid input files never end in anything but a plan or an input error.

Every file below is read by :func:`truckdrone.instances.read_problem` (a JSON
solution by :func:`read_solution` against its problem) after random bytes were
flipped, inserted, deleted or the file cut short.  The reader must return a
problem or raise :class:`InputError` — or one of the errors the CLI turns into
its ``error:`` line (``cli.main``: OS, decoding, nesting, overflow, memory).
"""

from __future__ import annotations

import shutil

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.conftest import DATA
from tests.hostile_corpus import EXAMPLES
from truckdrone.energy.errors import InputError
from truckdrone.instances import read_problem, read_solution

HANDLED = (InputError, OSError, UnicodeError, RecursionError, OverflowError, MemoryError)

SEEDS = [
    (EXAMPLES / "small-8.json", "json", None),
    (DATA / "bad" / "multitrip_json" / "problem_valid.json", "multitrip-json", None),
    (DATA / "bad" / "agatz" / "instance_valid.txt", "agatz", None),
    (DATA / "bad" / "cheng" / "instance_valid.txt", "cheng", None),
    (DATA / "mfstsp_tiny" / "tbl_locations.csv", "mfstsp", DATA / "mfstsp_tiny"),
    (DATA / "mfstsp_tiny" / "tbl_truck_travel_data_PG.csv", "mfstsp", DATA / "mfstsp_tiny"),
    (DATA / "bad" / "json" / "solution_valid.json", "solution", DATA / "bad" / "json" / "problem_valid.json"),
]

edit = st.tuples(st.sampled_from(["flip", "insert", "delete", "cut"]), st.floats(0, 1, exclude_max=True),
                 st.integers(0, 255))


def _mutate(data: bytes, edits) -> bytes:
    out = bytearray(data)
    for kind, where, byte in edits:
        if not out:
            break
        at = int(where * len(out))
        if kind == "flip":
            out[at] ^= byte or 1
        elif kind == "insert":
            out.insert(at, byte)
        elif kind == "delete":
            del out[at]
        else:
            del out[at:]
    return bytes(out)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.sampled_from(range(len(SEEDS))), edits=st.lists(edit, min_size=1, max_size=4))
def test_mutated_files_read_or_give_an_input_error(tmp_path, seed, edits):
    path, fmt, other = SEEDS[seed]
    case = tmp_path / f"case{seed}"
    shutil.rmtree(case, ignore_errors=True)
    case.mkdir()
    if fmt == "mfstsp":
        shutil.copytree(other, case, dirs_exist_ok=True)
        target = case / path.name
        target.write_bytes(_mutate(path.read_bytes(), edits))
        source, fmt = case, "mfstsp"
    else:
        source = case / path.name
        source.write_bytes(_mutate(path.read_bytes(), edits))
    try:
        if fmt == "solution":
            read_solution(source, read_problem(other))
        else:
            read_problem(source, fmt)
    except HANDLED:
        pass
