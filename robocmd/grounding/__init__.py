"""Grounding: the atoms of a command's elements in the robot's map, its near/far relations, and how well a
reading fits the map (shared/design.md, Grounding). The map format itself is robocmd.language.semantic_map.

A command's values are grounded in six phases, one module each; a phase imports only the phases before it
(tests/test_grounding_phases.py, tests/test_import_graph.py):

    value's words ("the mug on the table")
          |
          v
    1 mention      read_mention: the head phrase, the phrases after it, a pronoun, the determiners
          |
          v
    2 candidates   EntityNames: the entities the head names, narrowed by the rest of the words
          |
          v
    3 determiners  quantity, decide: of several, "a mug" (any one), "both mugs", "the closest mug"
          |
          v
    4 choice       choose, read_values, ground: one atom per value; pronouns; the chosen answer  <---------+
          |                                                                                                |
          v                                                                                                |
    5 status       references: grounded, ambiguous (the candidates described) or absent                    |
          |                                                                                                |
          v                                                                                                |
    6 question     settle: the first open question ("Which mug do you mean?"); clarify: the answer taken   |
          |                                                                                                |
          v                                                                                                |
    the person's answer --> answer (read_answer: which candidate, where, or cancel) ---- chosen --------+

Answers re-enter at the choice: the answer's entity is ``chosen`` for the element asked about, and phases 1-6 run
again over the command (robocmd.grounding.question.clarify). The CLI and CommandParser.clarify go through
robocmd.policy.take_any_answer, which hands a referent question to clarify.

Below every phase, the resources: words (the word classes), relations (distances, near), map_index (the map read
once per map object), meaning and wordnet (names by meaning), type_vocabulary (the lexicon's names of types) and
describe (what tells candidates apart, in words). Above the phases, what reads them: map_fit (how well a reading
fits the map, for grammar_nlu), reattach (a phrase moved where the map says it belongs) and map_note (the map line
of an LLM prompt).
"""
