"""Words the map does not list (issue 40): WordNet's reader, the match levels, the type vocabulary, and the result.

Every map here is made up (no HuRIC map holds these): the grounder is measured on maps and words it never saw. The
WordNet is a small one written by the tests in WordNet's own file format (wndb(5)), so that the tests run, and mean
the same, with or without Debian's wordnet-base; one test reads the real one when it is installed.
"""

from __future__ import annotations

import warnings

import pytest

import robocmd.grounding.wordnet as wordnet_module
from robocmd.grounding.choice import ground
from robocmd.grounding.map_fit import MapFit
from robocmd.grounding.map_index import use_vocabulary
from robocmd.grounding.question import settle
from robocmd.grounding.type_vocabulary import count_type_vocabulary, read_type_vocabulary
from robocmd.grounding.wordnet import WordNet
from robocmd.language.semantic_map import SemanticMap

# offset key -> (lexicographer file number, words, hypernym keys); 6 artifact, 17 object, 18 person, 4 act, 14 group
SYNSETS = {
    "entity": (3, ["entity"], []),
    "furniture": (6, ["furniture", "piece_of_furniture"], ["entity"]),
    "seat": (6, ["seat"], ["furniture"]),
    "sofa": (6, ["sofa", "couch", "lounge"], ["seat"]),
    "couch_paint": (6, ["couch"], ["entity"]),          # couch as a coat of paint: a rarer sense
    "machine": (6, ["machine"], ["entity"]),
    "computer": (6, ["computer", "computing_machine"], ["machine"]),
    "digital": (6, ["digital_computer"], ["computer"]),
    "pc": (6, ["personal_computer", "pc"], ["digital"]),
    "portable": (6, ["portable_computer"], ["pc"]),
    "laptop": (6, ["laptop", "laptop_computer"], ["portable"]),
    "pocket": (6, ["pocket_laptop"], ["laptop"]),       # five steps from computer: beyond MAX_HYPERNYM_STEPS
    "book": (6, ["book", "volume"], ["entity"]),
    "paperback": (6, ["paperback", "paperback_book"], ["book"]),
    "trouser": (6, ["trouser", "pant"], ["entity"]),
    "underwear": (6, ["pants", "drawers"], ["entity"]),
    "array": (14, ["table", "tabular_array"], ["entity"]),  # an abstraction: never a thing of a map
    "table": (6, ["table"], ["furniture"]),
    "rubbish_talk": (10, ["rubbish", "nonsense"], ["entity"]),
    "telephone": (6, ["telephone", "phone"], ["entity"]),
    "cellphone": (6, ["cellphone", "mobile_phone"], ["telephone"]),
    "cup": (6, ["cup"], ["entity"]),
    "coffee_cup": (6, ["coffee_cup"], ["cup"]),
}


def write_wordnet(folder) -> None:
    """index.noun, data.noun (each synset at its byte offset, 8 digits) and noun.exc of SYNSETS."""
    keys = list(SYNSETS)
    lines, offsets, at = {}, {}, 0
    for _ in range(2):  # offsets depend on line lengths, which depend on offsets' digits: fixed at 8, two passes
        at, offsets_new = 0, {}
        for key in keys:
            offsets_new[key] = at
            lex, words, hypernyms = SYNSETS[key]
            pointers = " ".join(f"@ {offsets.get(h, 0):08d} n 0000" for h in hypernyms)
            line = (f"{at:08d} {lex:02d} n {len(words):02x} " + " ".join(f"{w} 0" for w in words)
                    + f" {len(hypernyms):03d} {pointers} | gloss\n").replace("  ", " ")
            lines[key] = line
            at += len(line.encode("latin-1"))
        offsets = offsets_new
    licence = "  1 This is a test WordNet, in WordNet 3.0's format.\n"
    offsets = {k: v + len(licence) for k, v in offsets.items()}
    data = licence
    for key in keys:  # once more with the licence's length added
        lex, words, hypernyms = SYNSETS[key]
        pointers = " ".join(f"@ {offsets[h]:08d} n 0000" for h in hypernyms)
        data += (f"{offsets[key]:08d} {lex:02d} n {len(words):02x} " + " ".join(f"{w} 0" for w in words)
                 + f" {len(hypernyms):03d} {pointers} | gloss\n").replace("  ", " ")
    (folder / "data.noun").write_text(data, encoding="latin-1")
    senses: dict[str, list[str]] = {}
    for key in keys:
        for word in SYNSETS[key][1]:
            senses.setdefault(word, []).append(f"{offsets[key]:08d}")
    index = licence + "".join(f"{w} n {len(o)} 1 @ {len(o)} 0 {' '.join(o)}\n" for w, o in sorted(senses.items()))
    (folder / "index.noun").write_text(index, encoding="latin-1")
    (folder / "noun.exc").write_text("mice mouse\n", encoding="latin-1")


@pytest.fixture(autouse=True)
def test_wordnet(tmp_path, monkeypatch):
    write_wordnet(tmp_path)
    monkeypatch.setenv("WORDNET_DIR", str(tmp_path))
    wordnet_module._default.cache_clear()
    yield WordNet(tmp_path)
    wordnet_module._default.cache_clear()


def entity(atom, kind, refs, xyz=(0, 0, 0)):
    x, y, z = xyz
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": {"x": x, "y": y, "z": z},
            "contain_ability": False, "support_ability": False}


def a_map(*entities):
    return SemanticMap.from_json({"entities": list(entities)})


def theme(value, semantic_map, frame="Taking"):
    command = {"frames": [{"frame": frame, "elements": {"Theme": value}}]}
    return ground(command, f"take {value}", semantic_map)[0].get("Theme")


def reference(value, semantic_map):
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": value}}]}
    return settle(command, f"take {value}", semantic_map)["references"][0]


# ------------------------------------------------------------------ the reader


def test_the_reader_gives_senses_words_and_hypernyms(test_wordnet):
    first = test_wordnet.synset(test_wordnet.senses("laptop")[0])
    assert first.words == ("laptop", "laptop_computer") and first.lexname == "noun.artifact"
    assert test_wordnet.synset(first.hypernyms[0]).words == ("portable_computer",)
    assert test_wordnet.senses("personal computer") == test_wordnet.senses("personal_computer")
    # a plural: its own senses first, then its base form's (morphy): "pants" is underwear, and trousers
    assert [test_wordnet.synset(o).words[0] for o in test_wordnet.senses("pants")] == ["pants", "trouser"]
    assert test_wordnet.base_forms("mice")[0] == "mouse" and test_wordnet.senses("xylophone") == ()


def test_a_missing_wordnet_names_the_folder_and_the_fix(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"has no index\.noun.*wordnet-base.*WORDNET_DIR"):
        WordNet(tmp_path / "nowhere")


def test_without_wordnet_the_grounder_matches_listed_words_and_warns_once(tmp_path, monkeypatch):
    monkeypatch.setenv("WORDNET_DIR", str(tmp_path / "nowhere"))
    wordnet_module._default.cache_clear()
    semantic_map = a_map(entity("couch_1", "Couch", ["couch"]))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert theme("the sofa", semantic_map) is None and theme("the couch", semantic_map) == "couch_1"
        assert theme("the sofa", a_map(entity("couch_2", "Couch", ["couch"]))) is None
    assert len([w for w in caught if "WordNet" in str(w.message)]) == 1


def test_the_real_wordnet_when_installed(monkeypatch):
    monkeypatch.delenv("WORDNET_DIR")
    wordnet_module._default.cache_clear()
    real = WordNet.default()
    if real is None:
        pytest.skip("no WordNet in /usr/share/wordnet (apt-get install wordnet-base)")
    semantic_map = a_map(entity("couch_1", "Couch", ["couch"]), entity("computer_1", "Computer", ["computer"]),
                         entity("book_1", "Book", ["book"], (5, 5, 0)))
    assert theme("the sofa", semantic_map) == "couch_1"
    assert theme("my laptop", semantic_map) == "computer_1"
    assert theme("the paperback", semantic_map) == "book_1"
    assert theme("the giraffe", semantic_map) is None


# ------------------------------------------------------------------ the levels


def test_a_synonym_a_kind_of_and_nothing():
    semantic_map = a_map(entity("couch_1", "Couch", ["couch"], (1, 1, 0)), entity("pc_1", "Computer", ["computer"]),
                         entity("book_1", "Book", ["book"], (4, 4, 0)), entity("pants_1", "Pants", ["pants"]))
    assert theme("the sofa", semantic_map) == "couch_1"
    assert theme("the laptop", semantic_map) == "pc_1"
    assert theme("the black paperback", semantic_map) == "book_1"
    assert theme("my trousers", semantic_map) == "pants_1"      # "pants" read as the plural of "pant"
    assert theme("the pocket laptop", semantic_map) == "pc_1"    # "pocket laptop" is no lemma: "laptop"
    assert theme("the furniture", semantic_map) is None          # a more general word is no kind of a couch


def test_the_hypernym_distance_is_bounded():
    semantic_map = a_map(entity("machine_1", "Machine", ["machine"]))
    assert theme("the laptop", semantic_map) is None      # laptop .. computer, machine: 5 steps
    assert theme("the pc", semantic_map) == "machine_1"   # pc, digital computer, computer, machine: 3


def test_listed_words_beat_a_synonym_and_a_synonym_beats_a_kind_of():
    listed = a_map(entity("couch_1", "Couch", ["couch"]), entity("sofa_1", "Seat", ["sofa"], (5, 5, 0)))
    assert theme("the sofa", listed) == "sofa_1"
    levels = a_map(entity("pc_1", "Computer", ["computer"]), entity("laptop_1", "Notebook", ["laptop_computer"]))
    assert theme("the laptop", levels) == "laptop_1"  # synonym of laptop_1, only a kind of pc_1


def test_a_compound_wordnet_knows_is_read_as_one_word():
    # "mobile phone" means a cellphone, though its last word is listed by the telephone
    semantic_map = a_map(entity("phone_1", "Phone", ["phone"]), entity("cell_1", "Cellphone", ["cellphone"], (5, 5, 0)))
    assert theme("my mobile phone", semantic_map) == "cell_1"
    assert theme("the phone", semantic_map) == "phone_1"
    # ... and its first words still tell apart what it means: the cup that lists "coffee"
    cups = a_map(entity("cup_1", "Cup", ["cup"]), entity("cup_2", "Cup", ["cup", "coffee"], (5, 5, 0)))
    assert theme("the coffee cup", cups) == "cup_2"
    assert theme("the mobile phone", a_map(entity("cell_1", "Cellphone", ["mobile phone"]))) == "cell_1"  # listed


def test_several_entities_at_one_level_are_ambiguous_and_asked():
    semantic_map = a_map(entity("couch_1", "Couch", ["couch"]), entity("couch_2", "Couch", ["lounge"], (9, 9, 0)))
    ref = reference("the sofa", semantic_map)
    assert ref["status"] == "ambiguous" and {c["atom"] for c in ref["candidates"]} == {"couch_1", "couch_2"}


def test_senses_that_name_no_thing_never_match():
    # "table" as an array of numbers is an abstraction; "rubbish" here only as nonsense
    assert theme("the tabular_array", a_map(entity("table_1", "Table", ["table"]))) is None
    assert theme("the rubbish", a_map(entity("nonsense_1", "Nonsense", ["nonsense"]))) is None


def test_an_earlier_word_is_matched_by_meaning_never_only_listed():
    # "the washing line": the map has no line; a word before the head names a thing only when it is listed
    semantic_map = a_map(entity("couch_1", "Couch", ["couch"]))
    assert theme("the sofa line", semantic_map) is None
    assert theme("the couch line", semantic_map) == "couch_1"  # listed, as before


def test_references_say_how_the_words_matched():
    semantic_map = a_map(entity("couch_1", "Couch", ["couch"]), entity("pc_1", "Computer", ["computer"]),
                         entity("mug_1", "Mug", ["mug"]))
    assert reference("the sofa", semantic_map)["match"] == {"how": "synonym", "words": "sofa", "name": "couch"}
    assert reference("the laptop", semantic_map)["match"] == {"how": "kind of", "words": "laptop", "name": "computer"}
    assert reference("the mug", semantic_map)["match"] == {"how": "listed", "words": "mug"}


# ------------------------------------------------------------------ the type vocabulary


def test_the_type_vocabulary_counts_maps_and_keeps_a_words_own_type():
    maps = [{"map": {"entities": [entity("p", "Pillow", ["pillow", "cushion"]), entity("b", "Bowl", ["bowl"])]}},
            {"map": {"entities": [entity("p", "Pillow", ["cushion"]), entity("v", "Vase", ["vase", "bowl"])]}},
            {"map": {"entities": [entity("b", "Bowl", ["bowl"]), entity("v", "Vase", ["pot"])]}},
            {"map": {"entities": [entity("x", "Mat", ["rug"]), entity("y", "Carpet", ["rug"])]}},
            {"map": {"entities": [entity("x", "Mat", ["rug"]), entity("y", "Carpet", ["rug"])]}}]
    vocabulary = count_type_vocabulary(maps)
    assert vocabulary["Pillow"] == ["cushion"]            # "pillow": one map; "cushion": two
    assert vocabulary["Bowl"] == ["bowl"] and "Vase" not in vocabulary  # "bowl" is Bowl's; "pot" one map only
    assert "Mat" not in vocabulary and "Carpet" not in vocabulary  # "rug" is as much one's as the other's
    assert read_type_vocabulary({"type_vocabulary": vocabulary})["Pillow"] == {"cushion"}
    assert read_type_vocabulary({}) == {}


def test_the_type_vocabulary_is_the_last_level():
    semantic_map = a_map(entity("pillow_1", "Pillow", ["pillow"]), entity("couch_1", "Couch", ["couch"], (5, 5, 0)))
    use_vocabulary(semantic_map, {"Pillow": {"cushion"}, "Chair": {"sofa"}})
    assert theme("the cushion", semantic_map) == "pillow_1"
    assert theme("the cushions", semantic_map) == "pillow_1"
    assert reference("the cushion", semantic_map)["match"] == {"how": "type vocabulary", "words": "cushion",
                                                                "name": "cushion"}
    use_vocabulary(semantic_map, {"Couch": {"cushion"}, "Pillow": {"cushion"}})
    assert reference("the cushion", semantic_map)["status"] == "ambiguous"
    use_vocabulary(semantic_map, None)
    assert theme("the cushion", semantic_map) is None


def test_the_map_fit_reads_the_same_matching():
    # guided's map fit: "the laptop on the sofa" names a computer near a couch
    semantic_map = a_map(entity("pc_1", "Computer", ["computer"], (1, 1, 0)), entity("couch_1", "Couch", ["couch"],
                                                                                     (1, 2, 0)))
    fit = MapFit(semantic_map)
    assert fit({"frames": [{"frame": "Taking", "elements": {"Theme": "the laptop on the sofa"}}]}) == 1
    assert fit({"frames": [{"frame": "Bringing", "elements": {"Theme": "the laptop", "Goal": "to the sofa"}}]}) == -1


# ------------------------------------------------------------------ every method, through the parser


class Bring:
    """A words-only method (no maps): answers "bring the cushion to the sofa" for any text."""

    def predict_many(self, sentences):
        from robocmd.language.command import canonical_text

        command = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the cushion", "Goal": "to the sofa"}}]}
        return [{"output": canonical_text(command), "command": command, "attempts": [], "confidence": 0.9}
                for _ in sentences]


def test_every_method_grounds_through_the_parser_with_its_type_vocabulary(monkeypatch):
    import robocmd.parser as parser_module
    from robocmd.parser import CommandParser

    monkeypatch.setattr(parser_module, "load_method", lambda name, **options: Bring())
    semantic_map = {"entities": [entity("pillow_1", "Pillow", ["pillow"]), entity("couch_1", "Couch", ["couch"],
                                                                                  (9, 9, 0))]}
    lexicon = {"type_vocabulary": {"Pillow": ["cushion"]}}
    result = CommandParser("bring", type_vocabulary=lexicon).predict_many(["bring the cushion to the sofa"],
                                                                          [semantic_map])[0]
    assert result["command"]["groundings"] == [{"Theme": "pillow_1", "Goal": "couch_1"}] and result["executable"]
    assert [r["match"]["how"] for r in result["references"]] == ["type vocabulary", "synonym"]
    plain = CommandParser("bring").predict_many(["bring the cushion to the sofa"], [semantic_map])[0]
    assert plain["command"]["groundings"] == [{"Goal": "couch_1"}]  # no vocabulary: the cushion is absent
    assert plain["clarification"]["question"] == "I can't see a cushion here. Where is it?"


def test_the_lexicon_counts_the_type_vocabulary_of_the_training_maps():
    from robocmd.nlu.lexicon import training_lexicon

    record = {"id": "1", "sentence": "take the pillow", "tokens": [{"id": 1, "surface": "take"},
                                                                   {"id": 2, "surface": "the"},
                                                                   {"id": 3, "surface": "pillow"}],
              "frames": [{"frame": "Taking", "lexical_unit": {"tokens": [1], "text": "take"},
                          "elements": [{"type": "Theme", "tokens": [2, 3], "text": "the pillow"}]}],
              "map": {"entities": [entity("p", "Pillow", ["pillow", "cushion"])]}}
    lexicon = training_lexicon([record, {**record, "id": "2"}])
    assert lexicon["type_vocabulary"] == {"Pillow": ["cushion", "pillow"]}
