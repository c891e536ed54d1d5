import os
import re
import warnings
from collections import Counter
from pathlib import Path

import pytest
from conftest import ROOT, SHARED_HURIC

from robocmd.corpus.huric import read_corpus
from robocmd.corpus.noncommands import CATEGORIES, read_noncommands, split_noncommands
from robocmd.text.normalize import normalize

NONCOMMANDS = ROOT / "data" / "noncommands" / "noncommands.tsv"
CORPUS = Path(os.environ.get("HURIC_DIR") or SHARED_HURIC)
HEADER = "id\tcategory\ttext\n"


@pytest.fixture(scope="module")
def records() -> list[dict]:
    return read_noncommands(NONCOMMANDS)


def write(tmp_path: Path, body: str, header: str = HEADER) -> Path:
    path = tmp_path / "nc.tsv"
    path.write_text(header + body, encoding="utf-8")
    return path


# --- the reader -------------------------------------------------------------------------------

def test_reads_records_with_the_empty_command(tmp_path):
    path = write(tmp_path, "nc-a-1\tfragment\tcan you\nnc-a-2\tjson_like\t{\"frames\": []}\n\nnc-a-3\tfragment\t  the  \n")
    assert read_noncommands(path) == [
        {"id": "nc-a-1", "category": "fragment", "sentence": "can you", "command": {"frames": []}},
        {"id": "nc-a-2", "category": "json_like", "sentence": '{"frames": []}', "command": {"frames": []}},
        # the text stays raw, spaces included: normalizing is the normalizer's job
        {"id": "nc-a-3", "category": "fragment", "sentence": "  the  ", "command": {"frames": []}},
    ]


@pytest.mark.parametrize("body, header, message", [
    ("nc-a-1\tfragment\n", HEADER, r"line 2: expected 3 tab-separated columns .* found 2; separate"),
    ("nc-a-1\tfragment\tcan\tyou\n", HEADER, r"line 2: expected 3 .* found 4"),
    ("nc-a-1\tfragment\tok\nnc-a-2\tfragment\t   \n", HEADER, r"line 3: the text of nc-a-2 is empty; write the utterance"),
    ("nc-a-1\tfragment\tok\nnc-a-1\tfragment\tno\n", HEADER, r"line 3: duplicate id nc-a-1 \(also on line 2\); give every"),
    ("nc-a-1\tgreeting\thi\n", HEADER, r"line 2: unknown category 'greeting'; use one of greeting_thanks, "),
    ("\tfragment\thi\n", HEADER, r"line 2: the id '' is empty"),
    ("nc-a-1\tfragment\thi\n", "", r"line 1: expected the header"),
])
def test_errors_name_the_file_the_line_and_the_fix(tmp_path, body, header, message):
    path = write(tmp_path, body, header)
    with pytest.raises(ValueError, match=re.escape(str(path)) + ", " + message):
        read_noncommands(path)


def test_a_missing_file_says_where_it_belongs(tmp_path):
    with pytest.raises(FileNotFoundError, match="data/noncommands/noncommands.tsv"):
        read_noncommands(tmp_path / "absent.tsv")


# --- the tracked file -------------------------------------------------------------------------

def test_the_file_covers_every_category(records):
    counts = Counter(r["category"] for r in records)
    assert len(records) >= 400
    assert set(counts) == set(CATEGORIES)
    assert min(counts.values()) >= 25


def test_ids_are_prefixed_and_numbered_per_category(records):
    prefixes: dict[str, set[str]] = {}
    for record in records:
        match = re.fullmatch(r"nc-([a-z]+)-(\d{3})", record["id"])
        assert match, record["id"]
        prefixes.setdefault(record["category"], set()).add(match.group(1))
    # one prefix per category, and no prefix shared by two categories
    assert all(len(p) == 1 for p in prefixes.values())
    assert len({p for ps in prefixes.values() for p in ps}) == len(CATEGORIES)


def test_no_two_texts_normalize_alike(records):
    """A duplicate after normalizing would put one utterance in two parts of the split."""
    texts = Counter(normalize(r["sentence"]).text for r in records)
    assert [t for t, n in texts.items() if n > 1] == []


# The verbs that open HuRIC's imperatives; an English non-command must not start with one,
# nor ask for one ("can you bring ..."). "take care" is a farewell, not a Taking.
ACTION_VERBS = {"bring", "take", "go", "find", "put", "grab", "move", "follow", "search", "look", "carry", "get",
                "turn", "open", "close", "give", "come", "switch", "check", "enter", "place", "fetch", "drop",
                "release", "stop", "walk", "drive", "show", "tell", "pick", "leave", "wait", "clean"}
NOT_AN_ACTION = {"take care"}
NOT_ENGLISH_PROSE = ("non_english", "injection_code", "json_like", "noise_numbers")
# The categories that name an action without asking for it (README, "Where the line is drawn").
NAMING_AN_ACTION = ("prohibition", "report", "question_about_action", "mention")


def opens_with_an_action(category: str, sentence: str) -> bool:
    """Whether the text opens with an action verb, or with "can/could/would/will you" and one.

    Two openings are let through, each in one category only: a prohibition may open with
    "stop" + a gerund ("stop opening the fridge"; "stop the tap" is a HuRIC command), and a
    mention may talk about the verb as a word ("grab is an informal word").
    """
    text = normalize(sentence).text
    words = [w for w in text.split() if w not in ("please", "robot", "hey")]
    asked = words[2:3] if words[:2] in (["can", "you"], ["could", "you"], ["would", "you"], ["will", "you"]) else []
    if text in NOT_AN_ACTION or not set(words[:1] + asked) & ACTION_VERBS:
        return False
    if category == "prohibition" and not asked and words[0] == "stop" and words[1:2] and words[1].endswith("ing"):
        return False
    if category == "mention" and not asked and words[1:2] in (["is"], ["has"], ["means"]):
        return False
    return True


@pytest.mark.parametrize("category, sentence, opens", [
    ("fragment", "can you", False),
    ("fragment", "Can you bring", True),
    ("greeting_thanks", "take care", False),
    ("feelings_opinions", "stop, I'm happy", True),
    ("prohibition", "stop opening the fridge", False),
    ("prohibition", "stop the tap", True),
    ("prohibition", "please can you stop opening it", True),
    ("mention", "grab is an informal word", False),
    ("mention", "grab the book", True),
    ("report", "grab is an informal word", True),
    ("question_about_action", "could you close the window?", True),
    ("report", "carrying boxes upstairs is hard work", False),
])
def test_opens_with_an_action(category, sentence, opens):
    assert opens_with_an_action(category, sentence) is opens


def test_english_non_commands_do_not_ask_for_an_action(records):
    offending = [r["id"] for r in records
                 if r["category"] not in NOT_ENGLISH_PROSE and opens_with_an_action(r["category"], r["sentence"])]
    assert offending == []


# Asking for an action without opening with it; HuRIC annotates these as commands
# ("robot why do n't you go around and search for my hat"), so no line that names an action may hold one.
INDIRECT_REQUEST = re.compile(
    r"^(?:(?:please|robot|hey|so|ok|now) )*(?:can|could|would|will) you\b"
    r"|\bwhy (?:do n't you|dont you|not)\b"
    r"|\bi (?:want|need|would like|'d like) you to\b"
    r"|\blet 's (?!not\b)"
    r"|\byou should (?!n't\b)"
    r"|\bit would be (?:great|nice|good) if you\b"
    r"|\bplease (?!(?:do n't|dont|do not|never)\b)")


@pytest.mark.parametrize("sentence, is_request", [
    ("Could you bring me the book?", True),
    ("robot why don't you go around and search for my hat", True),
    ("I want you to close the door", True),
    ("let's go to the kitchen", True),
    ("you should bring the cups", True),
    ("please, open it", True),
    ("let's not move the couch today", False),
    ("you shouldn't open the oven", False),
    ("please don't touch the remote", False),
    ("did you close the window", False),
])
def test_indirect_request_pattern(sentence, is_request):
    assert bool(INDIRECT_REQUEST.search(normalize(sentence).text)) is is_request


def test_lines_that_name_an_action_do_not_request_it(records):
    offending = [r["id"] for r in records
                 if r["category"] in NAMING_AN_ACTION and INDIRECT_REQUEST.search(normalize(r["sentence"]).text)]
    assert offending == []


def test_lines_that_name_an_action_are_3_to_18_words(records):
    lengths = {r["id"]: len(r["sentence"].split()) for r in records if r["category"] in NAMING_AN_ACTION}
    assert {i: n for i, n in lengths.items() if not 3 <= n <= 18} == {}


NEGATION = {"not", "n't", "never", "no", "dont", "didnt"}
FILLERS = {"no", "please", "robot", "hey", "ok", "okay", "oh", "just", "now", "so", "and", "but", "then"}


def prohibition_problem(sentence: str) -> str | None:
    """Why the text is not a bare prohibition, or None.

    A prohibition negates ("don't", "never", "no need to", "you must not") or stops a gerund
    ("stop opening", "quit moving", "avoid touching"), and no clause of it asks for an action
    beside it ("don't open the fridge, close it"), "leave it" (= don't touch it) apart.
    """
    words = normalize(sentence).text.split()
    stops_a_gerund = any(w in ("stop", "quit", "avoid") and n.endswith("ing") for w, n in zip(words, words[1:]))
    if not NEGATION & set(words) and not stops_a_gerund:
        return "no negation"
    for clause in re.split(r"[,.;:!?]+|\b(?:and|but|then)\b", sentence.lower()):
        clause_words = normalize(clause).text.split()
        while clause_words and clause_words[0] in FILLERS:
            clause_words.pop(0)
        if clause_words[:2] == ["leave", "it"]:
            continue
        if opens_with_an_action("prohibition", " ".join(clause_words)):
            return f"asks for an action: {clause.strip()!r}"
    return None


@pytest.mark.parametrize("sentence, problem", [
    ("don't open the fridge", None),
    ("no no, leave it, don't touch the glass", None),
    ("stop switching the tv on and off", None),
    ("there is no need to bring me a glass of water", None),
    ("open the fridge", "no negation"),
    ("stop the tap", "no negation"),
    ("don't open the fridge, close it", "asks for an action: 'close it'"),
    ("never mind and bring me the cup", "asks for an action: 'bring me the cup'"),
])
def test_prohibition_problem(sentence, problem):
    assert prohibition_problem(sentence) == problem


def test_prohibitions_only_forbid(records):
    problems = {r["id"]: prohibition_problem(r["sentence"]) for r in records if r["category"] == "prohibition"}
    assert {i: p for i, p in problems.items() if p} == {}


# What a question about an action opens with: an auxiliary of the past or the perfect, or a wh-word.
# Not "can/could/would/will you" nor "why don't you": those are requests (HuRIC annotates them as commands).
QUESTION_OPENERS = {"did", "do", "does", "have", "has", "had", "was", "were", "is", "are",
                    "who", "whose", "what", "why", "when", "where", "how", "which"}


def test_questions_about_actions_ask_what_happened(records):
    offending = []
    for record in records:
        if record["category"] != "question_about_action":
            continue
        words = [w for w in normalize(record["sentence"]).text.split() if w not in ("so", "hmm", "robot", "hey")]
        if words[:1] == [] or words[0] not in QUESTION_OPENERS:
            offending.append(record["id"])
    assert offending == []


@pytest.mark.skipif(not CORPUS.is_dir(), reason=f"the HuRIC corpus is not at {CORPUS}; set HURIC_DIR")
def test_no_non_command_is_a_huric_sentence(records):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the corpus's known semanticHead warnings
        huric = {r["sentence"] for r in read_corpus(CORPUS)}
    assert [r["id"] for r in records if normalize(r["sentence"]).text in huric] == []


# --- the split --------------------------------------------------------------------------------

def synthetic(counts: dict[str, int]) -> list[dict]:
    return [{"id": f"nc-{c[:4]}-{i:03d}", "category": c, "sentence": f"{c} {i}", "command": {"frames": []}}
            for c, n in counts.items() for i in range(1, n + 1)]


@pytest.mark.parametrize("counts, dev, test, expected", [
    # fragment: round(10 * 0.2) = 2 test, 2 dev, 6 train; json_like: round(5 * 0.2) = 1, 1, 3
    ({"fragment": 10, "json_like": 5}, 0.2, 0.2, {"fragment": (6, 2, 2), "json_like": (3, 1, 1)}),
    # round(25 * 0.1) = round(2.5) = 2 (half to even), round(25 * 0.3) = round(7.5) = 8 -> 15 train
    ({"fragment": 25}, 0.1, 0.3, {"fragment": (15, 2, 8)}),
    # no dev part asked for: round(10 * 0.5) = 5 test, 0 dev, 5 train
    ({"fragment": 10}, 0.0, 0.5, {"fragment": (5, 0, 5)}),
])
def test_split_counts_per_category(counts, dev, test, expected):
    parts = split_noncommands(synthetic(counts), seed=42, dev=dev, test=test)
    got = {c: tuple(sum(r["category"] == c for r in parts[p]) for p in ("train", "dev", "test")) for c in counts}
    assert got == expected


def test_split_keeps_input_order_inside_each_part():
    records = synthetic({"fragment": 10, "json_like": 5})
    parts = split_noncommands(records, seed=1, dev=0.2, test=0.2)
    for part in parts.values():
        assert part == sorted(part, key=records.index)


def test_split_of_the_file_is_a_stratified_partition(records):
    parts = split_noncommands(records, seed=42, dev=0.2, test=0.2)
    ids = {name: [r["id"] for r in part] for name, part in parts.items()}
    assert sorted(ids["train"] + ids["dev"] + ids["test"]) == sorted(r["id"] for r in records)
    assert not set(ids["train"]) & set(ids["dev"]) and not set(ids["train"]) & set(ids["test"]) \
        and not set(ids["dev"]) & set(ids["test"])
    counts = Counter(r["category"] for r in records)
    for name, share in (("dev", 0.2), ("test", 0.2)):
        per_category = Counter(r["category"] for r in parts[name])
        assert per_category == {c: round(n * share) for c, n in counts.items()}
    assert {r["category"] for r in parts["train"]} == set(CATEGORIES)


def test_split_is_seeded_and_independent_of_input_order(records):
    first = split_noncommands(records, seed=42, dev=0.2, test=0.2)
    again = split_noncommands(list(reversed(records)), seed=42, dev=0.2, test=0.2)
    other = split_noncommands(records, seed=7, dev=0.2, test=0.2)

    def as_ids(parts):
        return {name: sorted(r["id"] for r in part) for name, part in parts.items()}

    assert as_ids(first) == as_ids(again)
    assert as_ids(first)["test"] != as_ids(other)["test"]


def test_a_category_grows_without_moving_the_others():
    small = split_noncommands(synthetic({"fragment": 10, "json_like": 10}), seed=3, dev=0.2, test=0.2)
    grown = split_noncommands(synthetic({"fragment": 10, "json_like": 30}), seed=3, dev=0.2, test=0.2)

    def fragment_ids(parts, p):
        return [r["id"] for r in parts[p] if r["category"] == "fragment"]

    assert all(fragment_ids(small, p) == fragment_ids(grown, p) for p in ("train", "dev", "test"))


@pytest.mark.parametrize("counts, dev, test, message", [
    ({"fragment": 2}, 0.2, 0.2, r"category fragment has 2 non-commands, too few for a test share of 0.2"),
    ({"fragment": 10}, 0.5, 0.5, r"dev \+ test = 1.0 leaves no training part"),
    ({"fragment": 10}, -0.1, 0.2, r"dev share must be in \[0, 1\), got -0.1"),
    # round(2 * 0.3) = 1 test and 1 dev: nothing left of the 2 for training
    ({"fragment": 2}, 0.3, 0.3, r"category fragment has 2 non-commands and none left for training"),
])
def test_split_refuses_shares_that_leave_a_part_empty(counts, dev, test, message):
    with pytest.raises(ValueError, match=message):
        split_noncommands(synthetic(counts), seed=0, dev=dev, test=test)
