"""The grounding runs in phases you can see (issue 49): mention, candidates, determiners, choice, status, question.

Two checks. The imports: each phase imports only the phases before it and the resources below them all
(robocmd/grounding/__init__.py draws the flow). The path of an answer: a person answers "Which mug do you mean?"
and the modules the answer goes through are traced (sys.setprofile); a module entered again after the answer had
gone on to another is a return, and a reader following the answer through the code meets few of them.
"""

from __future__ import annotations

import sys

from test_import_graph import import_graph

from robocmd.grounding.question import settle
from robocmd.language.semantic_map import SemanticMap
from robocmd.policy import take_any_answer

# In the order the grounding runs them; the answer to a question is read for the choice, and re-enters there.
PHASES = ["robocmd.grounding.mention", "robocmd.grounding.candidates", "robocmd.grounding.determiners",
          "robocmd.grounding.answer", "robocmd.grounding.choice", "robocmd.grounding.status",
          "robocmd.grounding.question"]
# What every phase may read: words, distances, the map's index and meanings, how to say an entity.
RESOURCES = {"robocmd.grounding.words", "robocmd.grounding.relations", "robocmd.grounding.wordnet",
             "robocmd.grounding.meaning", "robocmd.grounding.map_index", "robocmd.grounding.describe",
             "robocmd.grounding.type_vocabulary", "robocmd.reading_words"}
MAX_RETURNS = 3


def entity(atom, kind, refs, x, y, support=False, contain=False) -> dict:
    return {"atom": atom, "type": kind, "lexical_references": refs, "coordinates": {"x": x, "y": y, "z": 0},
            "contain_ability": contain, "support_ability": support}


# two mugs, one in the sink and one on the table, far apart; the robot in between
TWO_MUGS = SemanticMap.from_json({"entities": [
    entity("mug_1", "Mug", ["mug"], 1, 1), entity("mug_2", "Mug", ["mug"], 20, 20),
    entity("sink_1", "Sink", ["sink"], 1, 2, contain=True), entity("table_1", "Table", ["table"], 20, 21, support=True),
    entity("kitchen_1", "Kitchen", ["kitchen"], 0, 0), entity("robot_1", "Robot", ["robot"], 10, 10)]})
BRING_MUG = {"frames": [{"frame": "Bringing", "elements": {"Theme": "the mug", "Beneficiary": "me"}}]}


def modules_entered(run, counted: set[str]) -> list[str]:
    """The modules of ``counted`` that ``run()`` enters, in order, consecutive repeats collapsed. A module is entered
    when a function of it is called from another module (its own helpers and comprehensions keep it where it is)."""
    path: list[str] = []

    def profile(frame, event, arg):
        if event != "call":
            return
        module = frame.f_globals.get("__name__")
        caller = frame.f_back.f_globals.get("__name__") if frame.f_back is not None else None
        if module in counted and module != caller and (not path or path[-1] != module):
            path.append(module)

    sys.setprofile(profile)
    try:
        run()
    finally:
        sys.setprofile(None)
    return path


def returns(path: list[str]) -> int:
    """How many times the path enters a module it had already left. Example: a b a c b -> 2."""
    return sum(1 for k, module in enumerate(path) if module in path[:k])


def test_returns_counts_the_modules_entered_again():
    assert returns(["a", "b", "a", "c", "b"]) == 2 and returns(["a", "b", "c"]) == 0


def test_an_answer_to_which_mug_goes_through_the_phases_with_few_returns():
    sentence = "bring me the mug"
    asked = {"command": BRING_MUG, "normalized": sentence, "attempts": [], **settle(BRING_MUG, sentence, TWO_MUGS)}
    assert asked["clarification"]["question"] == "Which mug do you mean: the one in the sink, or the one on the table?"
    answered = {}
    path = modules_entered(lambda: answered.update(take_any_answer(asked, "the one on the table, please", TWO_MUGS)),
                           set(PHASES))
    assert answered["command"]["groundings"] == [{"Theme": "mug_2"}] and answered["executable"]
    short = [m.rsplit(".", 1)[1] for m in path]
    # the question takes the answer, the answer is read, and it re-enters at the choice: the command's values are
    # read again (phases 1-4) with the chosen mug, their status (5), and no question left (6)
    assert short[:2] == ["question", "answer"] and short.index("choice") < short.index("status"), short
    assert returns(path) <= MAX_RETURNS, short


def test_each_phase_imports_only_the_phases_before_it_and_the_resources():
    graph = import_graph()
    for k, phase in enumerate(PHASES):
        grounding = {m for m in graph[phase] if m.startswith("robocmd.grounding") or m == "robocmd.reading_words"}
        assert grounding <= set(PHASES[:k]) | RESOURCES, (phase, sorted(grounding - set(PHASES[:k]) - RESOURCES))
    for resource in RESOURCES:
        assert not graph[resource] & set(PHASES), resource
