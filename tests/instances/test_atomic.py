"""instances.atomic: the one writer of output files."""

import os

import pytest

from truckdrone.instances.atomic import OutputError, open_output, output_policy, remove_pending, write_text_atomic


def test_an_error_while_writing_leaves_the_old_file_and_no_temporary_file(tmp_path):
    out = tmp_path / "plan.json"
    out.write_text("old")
    with pytest.raises(RuntimeError):
        with open_output(out) as fh:
            fh.write("half")
            raise RuntimeError("disk full")
    assert out.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.json"]


def test_an_own_descriptor_is_written_through_at_its_offset(tmp_path):
    read_end, write_end = os.pipe()
    try:
        os.write(write_end, b"before ")
        write_text_atomic(f"/dev/fd/{write_end}", "plan")
        os.write(write_end, b" after")
    finally:
        os.close(write_end)
    with os.fdopen(read_end, "rb") as fh:
        assert fh.read() == b"before plan after"


def test_append_extends_the_file_in_place(tmp_path):
    log = tmp_path / "runs.csv"
    for row in ("a\n", "b\n"):
        with open_output(log, newline="", append=True) as fh:
            fh.write(row)
    assert log.read_text() == "a\nb\n"


def test_policy_protects_every_existing_file_in_an_input_folder(tmp_path):
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / "data.csv").write_text("x")
    with output_policy(inputs=[tmp_path / "in"]):
        with pytest.raises(OutputError, match="is an input of this run"):
            write_text_atomic(tmp_path / "in" / "data.csv", "y")
        write_text_atomic(tmp_path / "in" / "new.csv", "y")
        write_text_atomic(tmp_path / "in" / "new.csv", "y again")  # a file of this run may be rewritten
    assert (tmp_path / "in" / "new.csv").read_text() == "y again"
    assert (tmp_path / "in" / "data.csv").read_text() == "x"
    write_text_atomic(tmp_path / "in" / "data.csv", "z")  # outside the policy, an ordinary replacement
    assert (tmp_path / "in" / "data.csv").read_text() == "z"


def test_no_clobber_lets_a_run_extend_its_own_files(tmp_path):
    (tmp_path / "old.csv").write_text("x")
    with output_policy(no_clobber=True):
        with pytest.raises(OutputError, match="exists; not replaced"):
            write_text_atomic(tmp_path / "old.csv", "y")
        write_text_atomic(tmp_path / "new.csv", "a\n")
        with open_output(tmp_path / "new.csv", append=True) as fh:
            fh.write("b\n")
    assert (tmp_path / "new.csv").read_text() == "a\nb\n"


def test_a_missing_folder_is_named(tmp_path):
    with pytest.raises(OutputError, match="does not exist"):
        write_text_atomic(tmp_path / "no" / "plan.json", "x")


def test_remove_pending_deletes_the_temporary_file_of_a_write_in_progress(tmp_path):
    out = tmp_path / "plan.json"
    with pytest.raises(RuntimeError):
        with open_output(out) as fh:
            fh.write("half")
            assert [p.name for p in tmp_path.iterdir()][0].startswith(".plan.json.")
            remove_pending()  # what an abort on a second signal does before the process ends
            assert list(tmp_path.iterdir()) == []
            raise RuntimeError("aborted")
    assert list(tmp_path.iterdir()) == []
