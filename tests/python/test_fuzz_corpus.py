"""Every input the fuzzer ever failed on (tests/fuzz/corpus/<target>/) is run again in worker processes:
each must now be accepted or refused with a brachiate error. tests/fuzz/known/ holds failures still
being fixed elsewhere (the solvers' settings and exact two-reach gaps); they are run too, and each one
still failing is reported as an expected failure, so it shows when it is fixed."""

import pathlib
import subprocess
import sys

import pytest

FUZZ = pathlib.Path(__file__).parents[1] / "fuzz"
CORPUS = sorted(p for p in (FUZZ / "corpus").glob("*/*") if p.is_file())
KNOWN = sorted(p for p in (FUZZ / "known").glob("*/*") if p.is_file())


def replay(files, timeout):
    r = subprocess.run([sys.executable, str(FUZZ / "fuzz.py"), "--workers", "2", "--timeout", str(timeout),
                        "--verbose", "--replay", *map(str, files)], capture_output=True, text=True)
    outcomes = {}
    for line in r.stdout.splitlines():
        parts = line.split(None, 3)
        if len(parts) >= 3 and parts[2] in map(str, files):
            outcomes[parts[2]] = (parts[1], parts[3] if len(parts) > 3 else "")
    return r, outcomes


def test_the_crash_corpus_is_refused_or_read():
    assert CORPUS
    r, outcomes = replay(CORPUS, timeout=20)
    assert r.returncode == 0, r.stdout + r.stderr
    assert len(outcomes) == len(CORPUS)
    assert {o for o, _ in outcomes.values()} <= {"accepted", "refused"}


@pytest.fixture(scope="module")
def known_outcomes():
    return replay(KNOWN, timeout=5)[1]


@pytest.mark.parametrize("case", KNOWN, ids=[p.name for p in KNOWN])
def test_known_solver_failures(case, known_outcomes):
    outcome, detail = known_outcomes[str(case)]
    if outcome not in ("accepted", "refused"):
        pytest.xfail(f"{outcome} {detail} (issue 19 items 3 and 4, being fixed in the solvers)")
