import pytest

from robocmd.corpus.splitting import k_folds, train_test_split

RECORDS = [{"id": str(i)} for i in range(656)]


def test_sizes_and_disjoint():
    train, test = train_test_split(RECORDS, 0.1, seed=42)
    assert (len(train), len(test)) == (590, 66)
    assert not {r["id"] for r in train} & {r["id"] for r in test}
    assert len({r["id"] for r in train} | {r["id"] for r in test}) == 656


def test_deterministic_and_independent_of_input_order():
    a = train_test_split(RECORDS, 0.1, seed=42)
    b = train_test_split(list(reversed(RECORDS)), 0.1, seed=42)
    assert {r["id"] for r in a[1]} == {r["id"] for r in b[1]}
    assert {r["id"] for r in train_test_split(RECORDS, 0.1, seed=7)[1]} != {r["id"] for r in a[1]}


def test_known_answer_small():
    # random.Random(0).shuffle of ["0".."4"] sorted as strings gives ['2', '1', '0', '4', '3']
    _, test = train_test_split([{"id": str(i)} for i in range(5)], 0.2, seed=0)
    assert [r["id"] for r in test] == ["2"]


def test_folds_partition():
    folds = k_folds(RECORDS, 5, seed=1)
    tests = [{r["id"] for r in t} for _, t in folds]
    assert sum(len(t) for t in tests) == 656 and len(set().union(*tests)) == 656
    for train, test in folds:
        assert not {r["id"] for r in train} & {r["id"] for r in test}


@pytest.mark.parametrize("size", [0, 1, 1.5])
def test_bad_test_size(size):
    with pytest.raises(ValueError):
        train_test_split(RECORDS, size, seed=1)


def test_the_study_comparable_test_split_never_moves():
    """The 66 test commands of seed 42 are the ones every earlier figure was read on (dev came out of the
    other 590). Pinned by the sha256 of their sorted ids, on the real corpus."""
    import hashlib
    import os

    from conftest import SHARED_HURIC

    from robocmd.corpus.huric import read_corpus, resolve_corpus_dir

    folder = os.environ.get("HURIC_DIR") or str(SHARED_HURIC)
    if not os.path.isdir(folder):
        pytest.skip("the HuRIC corpus is not available")
    records = read_corpus(resolve_corpus_dir(folder))
    rest, test = train_test_split(records, 0.1, seed=42)
    ids = " ".join(sorted(r["id"] for r in test))
    assert hashlib.sha256(ids.encode()).hexdigest()[:16] == "dcc414c33013b324"
    train, dev = train_test_split(rest, 0.1, seed=42)
    assert (len(train), len(dev), len(test)) == (531, 59, 66)
