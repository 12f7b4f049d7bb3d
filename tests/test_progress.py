"""Progress of long runs: on a terminal only, quiet on request, every stage announced."""

import contextlib
import io

import pytest

from semiactive import cli
from semiactive.progress import Progress


class Terminal(io.StringIO):
    """A text stream that says it is a terminal."""

    def isatty(self):
        return True


def test_each_stage_is_announced_and_closed_with_its_time():
    stream = Terminal()
    progress = Progress(2, stream=stream)
    with progress.stage("first"):
        pass
    with progress.stage("second"):
        pass
    lines = stream.getvalue().replace("\r", "\n").splitlines()
    assert lines[0] == "[1/2] first ..."
    assert lines[1].startswith("[1/2] first: 0 s (total ")
    assert lines[2] == "[2/2] second ..."
    assert lines[3].startswith("[2/2] second: 0 s (total ")


@pytest.mark.parametrize("stream, quiet", [(io.StringIO(), False), (Terminal(), True)],
                         ids=["not a terminal", "quiet"])
def test_nothing_is_written_off_a_terminal_or_when_quiet(stream, quiet):
    progress = Progress(1, stream=stream, quiet=quiet)
    with progress.stage("work"):
        pass
    assert not progress.enabled and stream.getvalue() == ""
    assert not Progress.silent().enabled


@pytest.mark.parametrize("argv, enabled", [
    (["paper"], True), (["paper", "--quiet"], False),
    (["compare"], True), (["compare", "--quiet"], False)])
def test_the_command_line_shows_progress_unless_quiet(stubs, tmp_path, argv, enabled):
    stderr = Terminal()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(stderr):
        code = cli.main([argv[0], "--out", str(tmp_path / "out"), *argv[1:]])
    assert code == 0
    written = stderr.getvalue()
    if argv[0] == "paper":   # the stub study receives the command's Progress
        assert stubs["progress"] == (enabled, 4)
    else:
        assert ("[1/3] every control law" in written) is enabled
        assert ("[3/3] figures and report" in written) is enabled
    if not enabled:
        assert written == ""
