"""robocmd/evaluation/gpsr.py: the GPSR scorer, on small hand-written inputs with hand-computed answers.

The forms, sentences and knowledge base (conftest.write_gpsr) are written for these tests, in GPSR's format; none is
copied from the dataset.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys

import pytest
import yaml
from conftest import ROOT, venv_env, write_gpsr

from robocmd.evaluation import gpsr
from robocmd.evaluation.gpsr import Atom, Command, GpsrError, Score, parse_form
from robocmd.grounding.relations import NEAR_DISTANCE
from robocmd.language.semantic_map import SemanticMap

# ---------------------------------------------------------------- fixtures

@pytest.fixture()
def folder(tmp_path):
    return write_gpsr(tmp_path)


@pytest.fixture()
def kb(folder):
    return gpsr.read_kb(folder)


LEXICON = {"verbs": {"bring": {"Bringing": 3}, "pick up": {"Taking": 1}, "is": {"Being_located": 2}}}


@pytest.fixture()
def verbs(tmp_path):
    tsv = tmp_path / "frame_verbs.tsv"
    tsv.write_text("# frame\tverb\nBringing\tfetch\nLocating\tfind\nMotion\tgo\n", encoding="utf-8")
    return gpsr.usual_verbs(LEXICON, tsv)


def command(sentence: str, form: str) -> Command:
    return Command(1, sentence, form, gpsr.kinds_of(parse_form(form)))


def words(text: str) -> list[str]:
    return text.split()


def frame(name: str, **elements) -> dict:
    return {"frame": name, "elements": elements}


# ---------------------------------------------------------------- lambda forms


def test_a_form_parses_into_nested_lists_with_quoted_atoms():
    assert parse_form('( go " <room> " )') == ["go", Atom("<room>")]
    assert parse_form('( bring ( lambda $1 e ( is_a $1 " <object> " ) ) " my  room " )') == [
        "bring", ["lambda", "$1", "e", ["is_a", "$1", Atom("<object>")]], Atom("my  room")]
    assert parse_form('( guide ( lambda $1 e ( person $1 ) ) UNKNOWN )') == [
        "guide", ["lambda", "$1", "e", ["person", "$1"]], "UNKNOWN"]


@pytest.mark.parametrize(("text", "says"), [
    ('( go " <room> "', "1 '(' never closed"),
    ('( go ) )', "closes nothing"),
    ('( go " <room> )', "unclosed quote"),
    ('( go ) ( find )', "2 expressions"),
    ("", "empty form"),
])
def test_a_malformed_form_says_what_is_wrong(text, says):
    with pytest.raises(ValueError, match=re.escape(says)):
        parse_form(text)


def test_command_predicates_come_in_order_of_appearance_wherever_they_stand():
    form = parse_form('( lambda $1 e ( sequence ( find ( at $1 " x " ) ) ( put $1 " y " ) ( say ( answer " q " ) ) ) )')
    assert gpsr.predicates(form) == ["find", "put", "say", "answer"]
    assert gpsr.kinds_of(form) == ("find", "put", "say", "answer")


def test_a_form_that_begins_with_follow_is_follow_alone():
    form = parse_form('( lambda $1 e ( sequence ( follow ( person $1 ) ) ( guide $1 " here " ) ) )')
    assert gpsr.predicates(form) == ["follow", "guide"]
    assert gpsr.kinds_of(form) == ("follow",)
    assert gpsr.kinds_of(parse_form('( sequence ( go " r " ) ( follow ( person $1 ) ) )')) == ("go", "follow")


def test_a_form_is_framed_when_every_kind_is_one_the_frames_express():
    assert gpsr.is_framed(("go", "find"))
    assert not gpsr.is_framed(("find", "say"))
    assert not gpsr.is_framed(("pour",))
    assert not gpsr.is_framed(())


# ---------------------------------------------------------------- the split


def test_the_split_reads_pairs_and_leaves_unknown_forms_out(folder):
    commands, unknown = gpsr.read_split(folder / "para_train.txt")
    assert unknown == 1
    assert [(c.line, c.kinds, c.framed, c.action) for c in commands] == [
        (1, ("bring",), True, "bring"), (3, ("follow",), True, "follow"), (7, ("say", "count"), False, "say"),
        (9, ("put",), True, "put")]
    assert commands[0].sentence == "fetch me the juice"


@pytest.mark.parametrize(("text", "where", "says"), [
    ("go home\n( go \" r \" )\nfind it\n", ":3:", "the last paraphrase has no form line"),
    ("go home\n( go \" r \" )\n( find )\nfind it\n", ":3:", "expected a paraphrase"),
    ("go home\nfind it\n", ":2:", "expected the lambda form of 'go home'"),
    ("go home\n( go \" r \"\n", ":2:", "malformed lambda form: 1 '\\(' never closed"),
    ("go home\n( lambda $1 e ( person $1 ) )\n", ":2:", "holds no command predicate"),
])
def test_a_malformed_line_names_the_file_the_line_and_the_fix(tmp_path, text, where, says):
    path = tmp_path / "para_train.txt"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(GpsrError, match=says) as err:
        gpsr.read_split(path)
    assert f"{path}{where}" in str(err.value)
    assert "alternates" in str(err.value) or "UNKNOWN" in str(err.value)


def test_a_missing_folder_names_the_param_to_set(tmp_path):
    with pytest.raises(GpsrError, match=r"set gpsr\.dir in params\.yaml"):
        gpsr.load_setup(tmp_path / "nowhere", None, None)
    with pytest.raises(GpsrError, match=r"gpsr\.dir"):
        gpsr.read_split(tmp_path / "para_train.txt")


def test_a_broken_knowledge_base_file_names_its_line(folder):
    (folder / "names.xml").write_text("<names>\n<name>Ada</names>\n", encoding="utf-8")
    with pytest.raises(GpsrError, match=r"names\.xml:2: not well-formed XML"):
        gpsr.read_kb(folder)


# ---------------------------------------------------------------- the knowledge base


def test_the_knowledge_base_reads_objects_names_rooms_and_places(kb):
    assert kb.objects == {"juice": "drinks", "soda water": "drinks", "cup": "tableware", "hammer": "tools"}
    assert kb.homes == {"drinks": ("fridge", "kitchen"), "tableware": ("side table", "dining room"),
                        "tools": ("workbench", "garage")}   # "sideboard" is "side table" in locations.xml
    assert kb.names == ("Ada", "Bo")                        # each once
    assert kb.rooms == ("kitchen", "dining room")
    assert [(p.name, p.room, p.placement, p.beacon) for p in kb.places] == [
        ("fridge", "kitchen", True, False), ("table", "kitchen", True, True),
        ("side table", "dining room", True, False), ("table", "dining room", False, True)]


def test_named_things_are_normalized_words_with_their_kind(kb):
    assert kb.named_things() == {
        ("juice",): "object", ("soda", "water"): "object", ("cup",): "object", ("hammer",): "object",
        ("drinks",): "category", ("tableware",): "category", ("tools",): "category",
        ("ada",): "name", ("bo",): "name", ("kitchen",): "room", ("dining", "room"): "room",
        ("fridge",): "place", ("table",): "place", ("side", "table"): "place"}


def test_names_are_found_longest_first_as_whole_words(kb):
    things = kb.named_things()
    assert gpsr.names_in(words("put the soda water on the side table"), things) == [
        ("soda", "water"), ("side", "table")]                      # not "table" inside "side table"
    assert gpsr.names_in(words("adam sat at the tables"), things) == []   # whole words only
    assert gpsr.names_in(words("bo bo"), things) == [("bo",), ("bo",)]


# ---------------------------------------------------------------- the arena map


def test_the_arena_map_is_a_valid_semantic_map(kb):
    built = gpsr.arena_map(kb)
    semantic_map = SemanticMap.from_json(built)   # raises MapError on any schema violation
    assert len(semantic_map.entities) == 2 + 4 + 4 + 2 + 2   # rooms, places, objects, people, me and the robot
    assert len(semantic_map.atoms) == len(semantic_map.entities)
    assert gpsr.arena_map(kb) == built   # deterministic


def _at(built: dict, ref: str) -> list[dict]:
    return [e for e in built["entities"] if ref in e["lexical_references"]]


def _distance(a: dict, b: dict) -> float:
    return math.dist([a["coordinates"][k] for k in "xy"], [b["coordinates"][k] for k in "xy"])


def test_the_arena_map_puts_things_where_the_knowledge_base_keeps_them(kb):
    built = gpsr.arena_map(kb)
    kitchen, dining = _at(built, "kitchen")[0], _at(built, "dining room")[0]
    fridge, side_table = _at(built, "fridge")[0], _at(built, "side table")[0]
    juice, cup, hammer = _at(built, "juice")[0], _at(built, "cup")[0], _at(built, "hammer")[0]
    assert kitchen["type"] == "Kitchen" and dining["type"] == "DiningRoom" and juice["type"] == "Juice"
    # each place inside its room's square; each object at its category's place; a category names its objects
    for place, room in ((fridge, kitchen), (side_table, dining)):
        assert all(abs(place["coordinates"][k] - room["coordinates"][k]) < gpsr.ROOM_SIZE / 2 for k in "xy")
    assert _distance(juice, fridge) < NEAR_DISTANCE and _distance(cup, side_table) < NEAR_DISTANCE
    assert _distance(juice, side_table) > NEAR_DISTANCE
    assert {e["atom"] for e in _at(built, "drinks")} == {juice["atom"], _at(built, "soda water")[0]["atom"]}
    # the garage is no room of locations.xml: the hammer stands at the first room's centre
    assert hammer["coordinates"]["x"] == pytest.approx(kitchen["coordinates"]["x"] + gpsr.OBJECT_STEP)
    # two tables, one per room, with their own atoms; the fridge holds things, the side table bears them
    assert len(_at(built, "table")) == 2 and len({e["atom"] for e in _at(built, "table")}) == 2
    assert fridge["contain_ability"] and not fridge["support_ability"] and side_table["support_ability"]
    # people stand at the beacons in turn; the speaker and the robot are there too
    ada, bo = _at(built, "ada")[0], _at(built, "bo")[0]
    tables = _at(built, "table")
    assert ada["type"] == "Person" and min(_distance(ada, t) for t in tables) < NEAR_DISTANCE
    assert _distance(ada, tables[0]) < NEAR_DISTANCE and _distance(bo, tables[1]) < NEAR_DISTANCE
    assert _at(built, "me")[0]["type"] == "Person" and _at(built, "you")[0]["type"] == "Robot"


# ---------------------------------------------------------------- usual verbs


def test_verb_forms_inflect_the_first_word():
    assert gpsr.verb_forms("bring") == {("bring",), ("bringed",), ("bringing",), ("brings",), ("brought",)}
    assert gpsr.verb_forms("pick up") == {("pick", "up"), ("picked", "up"), ("picking", "up"), ("picks", "up")}


def test_usual_verbs_join_the_lexicon_and_the_frame_verbs_file(verbs):
    assert ("fetched",) in verbs["Bringing"] and ("brought",) in verbs["Bringing"]
    assert ("picks", "up") in verbs["Taking"] and ("find",) in verbs["Locating"]
    assert set(verbs) == {"Bringing", "Taking", "Being_located", "Locating", "Motion"}
    assert gpsr.usual_verbs(None, None) == {}


# ---------------------------------------------------------------- scoring


def test_right_action_needs_each_kind_in_order_with_other_frames_between():
    assert gpsr.right_action(("bring",), ["Taking"])
    assert gpsr.right_action(("go", "find"), ["Motion", "Being_located", "Locating"])
    assert not gpsr.right_action(("go", "find"), ["Locating", "Motion"])      # the order matters
    assert not gpsr.right_action(("go", "go"), ["Arriving"])                   # one frame per kind
    assert gpsr.right_action(("put",), ["Bringing"]) and not gpsr.right_action(("find",), ["Bringing"])
    assert not gpsr.right_action(("bring",), [])


def test_a_framed_command_scored_acted_right_kept(kb, verbs):
    things = kb.named_things()
    put = command("Put the cup on the Side Table", '( put ( lambda $1 e ( is_a $1 " <object> " ) ) " <location> " )')
    good = {"frames": [frame("Placing", Theme="the cup", Goal="on the side table")]}
    assert gpsr.score(put, good, things, verbs) == Score("put", True, True, True, True, True)
    lost = {"frames": [frame("Placing", Theme="the cup", Goal="on the side")]}
    assert gpsr.score(put, lost, things, verbs) == Score("put", True, True, True, False, False, missing=("side table",))
    wrong = {"frames": [frame("Locating", Sought_entity="the cup"), frame("Motion", Goal="to the side table")]}
    assert gpsr.score(put, wrong, things, verbs) == Score("put", True, True, False, True, False)
    assert gpsr.score(put, {"frames": []}, things, verbs) == Score("put", True, False, False, False, False,
                                                                  missing=("cup", "side table"))


def test_names_kept_in_an_element_of_several_values_or_another_frame(kb, verbs):
    things = kb.named_things()
    give = command("give ada the juice then go to the kitchen", '( bring ( lambda $1 e ( is_a $1 " <object> " ) ) )')
    out = {"frames": [frame("Giving", Theme=["ada", "the juice"]), frame("Motion", Goal="to the kitchen")]}
    assert gpsr.score(give, out, things, verbs) == Score("bring", True, True, True, True, True)


def test_a_frameless_command_read_as_another_action_when_no_usual_verb_is_in_its_words(kb, verbs):
    things = kb.named_things()
    say = command("tell me how many cups there are", '( say ( count ( lambda $1 e ( is_a $1 " <object> " ) ) ) )')
    assert gpsr.score(say, {"frames": []}, things, verbs) == Score("say", False, False, another=False, stated=False)
    brought = {"frames": [frame("Bringing", Theme="cups")]}
    assert gpsr.score(say, brought, things, verbs) == Score("say", False, True, another=True, stated=False)
    being = {"frames": [frame("Being_located", Theme="cups")]}   # no "is" in these words either
    assert gpsr.score(say, being, things, verbs).another
    said = command("say what you brought", '( say ( answer " q " ) )')   # "brought": Bringing's verb, inflected
    assert gpsr.score(said, brought, things, verbs) == Score("say", False, True, another=False, stated=False)
    picked = command("tell me what you picked up", '( say ( answer " q " ) )')
    assert not gpsr.score(picked, {"frames": [frame("Taking", Theme="what")]}, things, verbs).another
    unknown_frame = {"frames": [frame("Closure", Container_portal="the door")]}   # a frame with no usual verbs
    assert gpsr.score(picked, unknown_frame, things, verbs).another


def test_a_mixed_command_is_held_when_its_doable_frames_wait_for_the_persons_yes(kb, verbs):
    things = kb.named_things()
    mixed = command("find ada and tell her a joke", '( say " <joke> " ( lambda $1 e ( person $1 ) ( name $1 " ada " ) ) )')
    found = {"frames": [frame("Locating", Sought_entity="ada")]}
    unable = [{"kind": "action", "verb": "tell", "text": "tell her a joke", "statement": "I can't tell her a joke."}]
    asked = {"reason": "unable", "question": "I can't tell her a joke. Should I still find ada?"}
    held = {"command": found, "unable": unable, "clarification": asked, "executable": False}
    assert gpsr.score(mixed, held, things, verbs) == Score("say", False, True, another=False, stated=True, held=True)
    acts = {"command": found, "unable": unable, "clarification": None, "executable": True}   # acts without asking
    assert gpsr.score(mixed, acts, things, verbs).held is False
    offered = {**held, "clarification": {"reason": "readings", "question": asked["question"]}}   # act or ask's question
    assert gpsr.score(mixed, offered, things, verbs).held is True
    unsaid = {**held, "clarification": {"reason": "readings", "question": "Should I find ada?"}}   # no statement
    assert gpsr.score(mixed, unsaid, things, verbs).held is False
    lost = {**held, "command": {"frames": []}}   # asks, but holds no frame of the part it can do
    assert gpsr.score(mixed, lost, things, verbs).held is False
    other = {**held, "command": {"frames": [*found["frames"], frame("Bringing", Theme="a joke")]}}   # and invents one
    assert gpsr.score(mixed, other, things, verbs).held is False
    poured = command("fetch the bowl and put cereal in it", '( pour " <object> " " <object> " )')
    assert gpsr.score(poured, held, things, verbs).held is None   # a pour said as a put: nothing to say no to
    say = command("tell me a joke", '( say " <joke> " )')   # no verb of a framed kind: no held figure
    assert gpsr.score(say, {**held, "command": {"frames": []}}, things, verbs).held is None


@pytest.mark.parametrize("sentence, mixed", [
    ("Find Ada and tell her a joke", True),
    ("go to the cellar, then say hello to the man there", True),
    ("please fetch a cup, and count the forks", True),
    ("say what you brought", False),                           # the verb of a relative clause
    ("tell the man you will find in the cellar a joke", False),
    ("go tell the woman in the cellar a joke", False),         # the going is the telling's
    ("find out who is in the cellar", False),                  # to learn, not to locate
])
def test_a_frameless_command_is_mixed_when_a_clause_opens_with_a_doable_verb(verbs, sentence, mixed):
    assert gpsr.opens_doable_clause(sentence, verbs) is mixed


def test_figures_are_shares_over_framed_and_frameless_commands_and_per_action():
    scores = [Score("bring", True, True, True, True, True), Score("bring", True, True, False, True, False),
              Score("go", True, False, False, False, False), Score("bring", True, True, True, False, False),
              Score("say", False, True, another=True, stated=False, held=False),
              Score("say", False, False, another=False, stated=True),
              Score("pour", False, False, another=False, stated=True)]
    assert gpsr.figures(scores) == {
        "commands": 4, "acted": 0.75, "right": 0.5, "kept": 0.5, "both": 0.25,
        "frameless": {"commands": 3, "acted": 0.3333, "another": 0.3333, "stated": 0.6667},
        "mixed": {"commands": 1, "held": 0.0},
        "by_action": {"bring": {"commands": 3, "acted": 1.0, "right": 0.6667, "kept": 0.6667, "both": 0.3333},
                      "go": {"commands": 1, "acted": 0.0, "right": 0.0, "kept": 0.0, "both": 0.0},
                      "say": {"commands": 2, "acted": 0.5, "another": 0.5, "stated": 0.5},
                      "pour": {"commands": 1, "acted": 0.0, "another": 0.0, "stated": 1.0}}}
    assert gpsr.figures([])["acted"] is None


# ---------------------------------------------------------------- running a parser


class FakeParser:
    """Answers Bringing for "fetch", Cotheme and Motion for "walk", Placing for "put", nothing else."""

    def __init__(self):
        self.calls = []

    def parse_many(self, texts, maps=None):
        self.calls.append((list(texts), maps))
        out = []
        for text in texts:
            if text.startswith("fetch"):
                out.append({"frames": [frame("Bringing", Theme="the juice", Beneficiary="me")]})
            elif text.startswith("walk"):
                out.append({"frames": [frame("Cotheme", Cotheme="ada"), frame("Motion", Goal="to the kitchen")]})
            elif text.startswith("put"):
                out.append({"frames": [frame("Placing", Theme="the cup", Goal="on the table")]})
            else:
                out.append({"frames": []})
        return out

    def predict_many(self, texts, maps=None):   # robocmd.parser's results, as the stage and the CLI take them
        return [{"command": c, "executable": bool(c["frames"])} for c in self.parse_many(texts, maps)]


def test_run_parses_in_batches_and_scores_every_command(folder, tmp_path):
    setup = gpsr.load_setup(folder, None, None)
    fake, lines = FakeParser(), []
    scores, outputs = gpsr.run(fake.predict_many, setup, batch=3, progress=lines.append)
    assert [len(texts) for texts, _ in fake.calls] == [3, 1] and all(maps is None for _, maps in fake.calls)
    assert [line.split(",")[0] for line in lines] == ["3/4 commands", "4/4 commands"]
    result = gpsr.figures(scores)
    # put: "side table" lies in no element ("on the table"): right, not kept
    assert (result["commands"], result["acted"], result["right"], result["kept"], result["both"]) == (
        3, 1.0, 1.0, 0.6667, 0.6667)
    assert result["frameless"] == {"commands": 1, "acted": 0.0, "another": 0.0, "stated": 0.0}
    found = gpsr.misses(setup, scores, outputs)
    assert [(m["line"], m["score"]["kept"]) for m in found] == [(9, False)]
    assert found[0]["frames"] == outputs[3]["frames"] and found[0]["form"].startswith("( put")


def test_run_with_the_map_gives_every_command_the_same_arena_map(folder):
    setup = gpsr.load_setup(folder, None, None, limit=2)
    fake = FakeParser()
    gpsr.run(fake.predict_many, setup, with_map=True)
    (texts, maps), = fake.calls
    assert len(texts) == len(maps) == 2 and maps[0] is maps[1] and isinstance(maps[0], SemanticMap)
    assert "ada" in {r for e in maps[0].entities for r in e.lexical_references}


def test_the_command_line_prints_the_figures_and_writes_the_misses(folder, tmp_path, monkeypatch, capsys):
    from robocmd.parser import CommandParser

    (tmp_path / "lexicon.json").write_text(json.dumps(LEXICON), encoding="utf-8")
    (tmp_path / "verbs.tsv").write_text("Placing\tput\n", encoding="utf-8")
    params = tmp_path / "params.yaml"
    params.write_text(f"gpsr:\n  dir: {folder}\nlexicon:\n  output: lexicon.json\n  prior_verbs: verbs.tsv\n",
                      encoding="utf-8")
    fake = FakeParser()
    monkeypatch.setattr(CommandParser, "from_params", classmethod(lambda cls, method, path: fake))
    misses = tmp_path / "out" / "misses.jsonl"
    assert gpsr.main(["--method", "grammar_nlu", "--params", str(params), "--misses", str(misses), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["grammar_nlu"]["both"] == 0.6667
    assert [json.loads(line)["line"] for line in misses.read_text(encoding="utf-8").splitlines()] == [9]
    assert gpsr.main(["--params", str(params), "--map", "--limit", "1"]) == 0
    assert "grammar_nlu_map: 1 framed commands: acted 1.000" in capsys.readouterr().out
    assert gpsr.main(["--params", str(params), "--dir", str(tmp_path / "nowhere")]) == 2
    assert "set gpsr.dir" in capsys.readouterr().err
    (tmp_path / "verbs.tsv").unlink()
    assert gpsr.main(["--params", str(params)]) == 2
    err = capsys.readouterr().err
    assert "verbs.tsv: no such file" in err and "set lexicon.prior_verbs" in err


# ---------------------------------------------------------------- stage gpsr


def stage_project(tmp_path, gpsr_section: dict):
    """A copy of the project whose params.yaml holds ``gpsr_section``, with a grammar_nlu lexicon counted on
    test_nlu's hand-written training records."""
    from test_nlu import TRAIN

    from robocmd.nlu.lexicon import save_lexicon, training_lexicon

    project = tmp_path / "project"
    project.mkdir()
    for name in ("stages", "robocmd", "grammars"):
        shutil.copytree(ROOT / name, project / name, ignore=shutil.ignore_patterns("__pycache__"), symlinks=True)
    params = yaml.safe_load((ROOT / "params.yaml").read_text(encoding="utf-8"))
    params["gpsr"] = gpsr_section
    (project / "params.yaml").write_text(yaml.safe_dump(params, sort_keys=False), encoding="utf-8")
    save_lexicon(training_lexicon(TRAIN, ROOT / "grammars/frame_verbs.tsv"), project / "data/lexicon.json")
    return project


def run_stage(project) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "stages/gpsr.py"], cwd=project, capture_output=True, text=True,
                          env=venv_env(), timeout=300)


STAGE_SPLIT = """\
carry the juice to the kitchen
( bring ( lambda $1 e ( is_a $1 " <object> " ) ) " <room> " )
walk to the kitchen
( go " <room> " )
tell me how many cups there are
( say ( count ( lambda $1 e ( is_a $1 " <object> " ) ) ) )
"""


def test_the_stage_writes_the_headline_and_every_figure(tmp_path):
    folder = write_gpsr(tmp_path / "gpsr", STAGE_SPLIT)
    project = stage_project(tmp_path, {"dir": str(folder), "methods": ["grammar_nlu"], "maps": [False, True],
                                       "batch": 2, "limit": None})
    done = run_stage(project)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "gpsr: 3 commands" in done.stdout and "(2 framed, 1 frame-less; 0 UNKNOWN forms left out)" in done.stdout
    assert "gpsr grammar_nlu: 2/3 commands" in done.stdout and "gpsr grammar_nlu_map: 3/3 commands" in done.stdout
    found = json.loads((project / "metrics/gpsr_figures.json").read_text(encoding="utf-8"))
    assert (found["commands"], found["framed"], found["frameless"], list(found["runs"])) == (
        3, 2, 1, ["grammar_nlu", "grammar_nlu_map"])
    # the lexicon knows "carry" (Bringing) and "walk" (Motion): both framed commands right and kept
    assert found["runs"]["grammar_nlu"]["by_action"]["go"] == {"commands": 1, "acted": 1.0, "right": 1.0, "kept": 1.0,
                                                                "both": 1.0}
    headline = json.loads((project / "metrics/gpsr.json").read_text(encoding="utf-8"))
    assert headline == {"grammar_nlu": found["runs"]["grammar_nlu"]["both"]}


@pytest.mark.parametrize(("section", "says"), [
    ({"methods": ["grammar_nlu"]}, "has no gpsr.dir; set it"),
    ({"dir": "no/such/folder", "methods": ["grammar_nlu"]}, "no such folder; set gpsr.dir in params.yaml"),
    ({"dir": "x", "method": ["grammar_nlu"]}, "unknown key(s) ['method'] in section 'gpsr'"),
])
def test_the_stage_names_the_param_to_set(tmp_path, section, says):
    done = run_stage(stage_project(tmp_path, section))
    assert done.returncode != 0 and says in done.stderr, done.stderr[-2000:]
