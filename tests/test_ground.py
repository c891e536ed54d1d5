import pytest

from robocmd.grounding.choice import ground
from robocmd.grounding.mention import read_mention
from robocmd.grounding.relations import distance, fit_near_threshold, is_far, is_near
from robocmd.language.semantic_map import MapError, SemanticMap


def entity(atom, kind, refs, xyz=(0, 0, 0)):
    x, y, z = xyz
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": {"x": x, "y": y, "z": z},
            "contain_ability": False, "support_ability": False}


MAP = {"entities": [
    entity("book_1", "Book", ["book", "novel"], (2, 13, 0)),
    entity("room_1", "Room", ["room"], (9, 14, 0)),
    entity("livingroom_1", "LivingRoom", ["livingroom", "living room"], (5, 5, 0)),
    entity("bedroom_1", "Bedroom", ["bedroom"], (1, 1, 0)),
    entity("light_1", "Light", ["light", "lamp"], (3, 3, 0)),
    entity("washer_1", "Washing_machine", ["washer"], (7, 1, 0)),
    entity("table_1", "Table", ["table"], (10, 10, 0)),
    entity("mug_1", "Mug", ["mug", "cup"], (1, 9, 0)),       # far from the table
    entity("mug_2", "Mug", ["mug", "cup"], (11, 11, 0)),     # near it: distance sqrt(2)
    entity("thing_3", "Cup", ["cup", "coffee"], (20, 20, 0)),  # its atom says nothing
    entity("bag_1", "Bag", ["bag"], (4, 4, 0)),
    entity("kitchen_1", "Kitchen", ["kitchen"], (13, 5, 0)),
    entity("coke_1", "Coke", ["coke"], (13, 6, 0)),
    entity("person_1", "Person", ["person", "man"], (5, 13, 0)),
    entity("me_1", "Person", ["person", "user", "me"], (8, 11, 0)),
    entity("robot_1", "Robot", ["robot", "you", "yourself"], (0, 0, 0)),
]}


def grounded(frame, elements, sentence=None):
    command = {"frames": [{"frame": frame, "elements": elements}]}
    return ground(command, sentence or " ".join(v if isinstance(v, str) else " ".join(v) for v in elements.values()),
                  MAP)[0]


@pytest.mark.parametrize("value, atom", [
    ("the book", "book_1"),
    ("the novel", "book_1"),                       # any lexical reference
    ("to the living room", "livingroom_1"),        # the multi-word name before "room" alone
    ("into the room", "room_1"),
    ("in the bed room", "bedroom_1"),              # written together: "bedroom"
    ("the lights", "light_1"),                     # plural
    ("towards the washing machine", "washer_1"),   # the type's words: Washing_machine
    ("my handbag", "bag_1"),                       # a compound's tail
    ("to the center of the kitchen", "kitchen_1"),  # through "of" when the head names nothing
    ("the coke that is in the kitchen", "coke_1"),  # a clause ends the head phrase
    ("the book and the lamp", "book_1"),           # the first conjunct is the head
    ("away from the table", "table_1"),
    ("the mug on the table", "mug_2"),             # of two mugs, the one near the table
    ("the coffee cup", "thing_3"),                 # of three cups, the one a modifier names
    ("the person in front of me", "person_1"),     # the person, not the speaker
    ("me", "me_1"),
    ("to me", "me_1"),
    ("you", "robot_1"),
])
def test_grounds_the_head(value, atom):
    assert grounded("Bringing", {"Theme": value}) == {"Theme": atom}


@pytest.mark.parametrize("value", [
    "the mug",                   # two mugs, nothing to tell them apart: never a guess
    "the laptop on the table",   # no laptop in the map: not the table either
    "the garage",
    "slowly",
])
def test_no_atom_when_no_entity_fits(value):
    assert grounded("Bringing", {"Theme": value}) == {}


def test_pronoun_takes_the_last_object_of_an_earlier_frame():
    # "take the book from the table and put it on the table": it is the book (the table is a Source)
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the book", "Source": "from the table"}},
                          {"frame": "Placing", "elements": {"Theme": "it", "Goal": "in the kitchen"}}]}
    assert ground(command, "take the book from the table and put it in the kitchen", MAP) == [
        {"Theme": "book_1", "Source": "table_1"}, {"Theme": "book_1", "Goal": "kitchen_1"}]


def test_pronoun_never_names_its_own_frame_and_falls_back_to_places():
    # "look at the table and leave the book on it": it is the table, not the book of its own frame
    command = {"frames": [{"frame": "Perception_active", "elements": {"Phenomenon": "at the table"}},
                          {"frame": "Placing", "elements": {"Theme": "the book", "Goal": "on it"}}]}
    assert ground(command, "look at the table and leave the book on it", MAP)[1] == {"Theme": "book_1", "Goal": "table_1"}
    # nothing said before: no atom
    alone = {"frames": [{"frame": "Taking", "elements": {"Theme": "it"}}]}
    assert ground(alone, "take it", MAP) == [{}]


def test_sentence_order_not_element_order_decides_what_came_before():
    # Goal comes before Theme in the sentence, after it in the action list
    command = {"frames": [{"frame": "Motion", "elements": {"Goal": "to the washer"}},
                          {"frame": "Change_operational_state", "elements": {"Device": "it"}}]}
    assert ground(command, "move to the washer and turn it on", MAP)[1] == {"Device": "washer_1"}


def test_several_values_get_a_list_only_when_all_are_grounded():
    assert grounded("Motion", {"Goal": ["to the kitchen", "in the bed room"]},
                    "go to the kitchen and then in the bed room") == {"Goal": ["kitchen_1", "bedroom_1"]}
    assert grounded("Motion", {"Goal": ["to the kitchen", "in the garage"]},
                    "go to the kitchen and then in the garage") == {}


def test_tokens_give_lemmas():
    tokens = [{"surface": "take", "lemma": "take"}, {"surface": "the", "lemma": "the"},
              {"surface": "novels", "lemma": "novel"}]
    assert ground({"frames": [{"frame": "Taking", "elements": {"Theme": "the novels"}}]}, tokens, MAP) == [
        {"Theme": "book_1"}]


def test_a_map_object_or_text_and_a_malformed_map():
    command = {"frames": [{"frame": "Taking", "elements": {"Theme": "the book"}}]}
    assert ground(command, "take the book", SemanticMap.from_json(MAP)) == [{"Theme": "book_1"}]
    with pytest.raises(MapError, match=r"entities\[0\]: no 'atom'"):
        ground(command, "take the book", {"entities": [{"type": "Book"}]})


def test_read_mention():
    mention = read_mention("on the big table near the door")
    assert (mention.head, mention.rest, mention.pronoun) == (("big", "table"), (("near", ("door",)),), False)
    assert read_mention("this one").pronoun and read_mention("on it").pronoun
    assert not read_mention("this book").pronoun


# ---------------------------------------------------------------- relations


def test_near_and_far():
    m = SemanticMap.from_json(MAP)
    mug, table, far_mug = m.entity("mug_2"), m.entity("table_1"), m.entity("mug_1")
    assert distance(mug, table) == pytest.approx(2 ** 0.5)   # (11, 11) - (10, 10)
    assert is_near(mug, table) and is_far(far_mug, table)    # sqrt(2) <= 1.5; sqrt(81 + 1) > 1.5
    assert not is_near(mug, table, threshold=1.0)


def test_fit_near_threshold_known_answer():
    # the element "the mug on the table" links its head (mug) and the table: related at distance 1;
    # the head and the lamp: unrelated at 3. Thresholds: 1 -> TPR 1 - FPR 0 = 1. So 1.0.
    record = {"map": {"entities": [entity("mug_1", "Mug", ["mug"], (0, 0, 0)), entity("table_1", "Table", ["table"], (1, 0, 0)),
                                   entity("lamp_1", "Light", ["lamp"], (3, 0, 0))]},
              "groundings": [{"token": 2, "atom": "mug_1"}, {"token": 5, "atom": "table_1"}],
              "frames": [{"frame": "Taking", "elements": [{"type": "Theme", "tokens": [1, 2, 3, 4, 5], "atom": "mug_1"}]}]}
    assert fit_near_threshold([record]) == 1.0
    with pytest.raises(ValueError, match="no related or no unrelated pairs"):
        fit_near_threshold([{**record, "groundings": []}])
