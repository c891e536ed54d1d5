"""The ``guided`` method: grammar_nlu and constrained on every command, each helping the other.

1. ``grammar_nlu`` parses the command (3 ms);
2. ``constrained`` decodes it with the grammar's parse as its *draft*: where the LLM agrees with
   the parse, which is most of the time, the parse's tokens are checked in one forward pass
   instead of one pass each (speculative decoding in robocmd.decoding.generate; the LLM's output is its
   greedy output, token for token, so the draft changes the speed only);
3. the answer is the one of the two with the higher *calibrated* confidence: each method's
   confidence raised to its own ``confidence_power``, both fitted on dev
   (scripts/tune_confidence.py), so that the two are on one scale. When both agree, that is the
   answer, with the higher of the two confidences.
4. with the robot's semantic map, grammar_nlu reads the command with it (the map chooses between its
   readings, robocmd.grounding.map_fit), and when the two answers differ in their elements but not in their
   number of frames, the one the map bears out better (robocmd.grounding.map_fit.MapFit) wins; the
   confidences decide a tie, and answers with more or fewer frames. Where the decoder says "no command" to a
   description of things the map holds ("the fridge is on your right side"), the grammar's description wins.
5. where the grammar read words HuRIC never had by their meaning (a verb by WordNet or FrameNet, a want, going with
   someone: ``reads_new_words``), the decoder's answer wins only with the grammar's frames: it may correct their
   elements. The decoder was trained on HuRIC too and has not seen those words.
6. where the decoder kept some of the grammar's frames and dropped another (``drops_a_frame``: "go to the fireplace,
   find her and follow her" without its Cotheme), the grammar's answer wins: it read that clause.
7. where the grammar read a clause of an action it has no frame for ("go to the hall and lock the door":
   ``unable``), the decoder's answer may not name a frame the grammar's reading does not have (``invents``): it
   would read those words as a frame of another action. It may still correct the elements of the grammar's frames.
   The parts no frame holds at all ("tell her a joke") never reach guided: the parser takes them out first
   (robocmd.text.unable).

Designs tried on dev (docs/methods.md, "guided"): stacking, the grammar's parse in the prompt of an
adapter trained on cross-fitted parses, copied the parse on 56 of 59 dev commands and scored
below either method; this selector scored above both.
"""

from __future__ import annotations

from collections import Counter

from robocmd.decoder_gate import DecoderGate
from robocmd.grounding.map_fit import MapFit
from robocmd.grounding.map_note import map_notes
from robocmd.language.command import canonical_text, element_values
from robocmd.language.confidence import calibrated
from robocmd.language.results import attempt, is_failure, result
from robocmd.nlu.trust import STATEMENT_FRAMES  # a statement of the scene: Being_located, Being_in_category


def describes_surroundings(command: dict, semantic_map) -> bool:
    """Whether every frame of the command is a description and one of its elements names a thing of the map."""
    frames = command["frames"]
    return (bool(frames) and all(f["frame"] in STATEMENT_FRAMES for f in frames)
            and MapFit(semantic_map).names_something(command))


def extends(longer: dict, shorter: dict) -> bool:
    """Whether ``longer`` has ``shorter``'s frames in order, each with all of its elements, every value the same or
    grown around it, and more words than it: an element more, or a value longer ("straight to the kitchen").

    Example: extends({"frames": [{"frame": "Motion", "elements": {"Goal": "to it", "Manner": "slowly"}}]},
                     {"frames": [{"frame": "Motion", "elements": {"Goal": "to it"}}]}) is True
    """
    ours, theirs = longer["frames"], shorter["frames"]
    if not theirs or [f["frame"] for f in ours] != [f["frame"] for f in theirs]:
        return False
    grew = False
    for mine, other in zip(ours, theirs):
        if not set(other["elements"]) <= set(mine["elements"]):
            return False
        for element, value in other["elements"].items():
            have, had = element_values(mine["elements"][element]), element_values(value)
            if len(have) != len(had) or any(f" {b} " not in f" {a} " for a, b in zip(have, had)):
                return False
            grew |= have != had
        grew |= set(mine["elements"]) != set(other["elements"])
    return grew


def invents(reply: dict, parse: dict) -> list[str]:
    """The frames the decoder's reply names beyond the grammar's parse, where the grammar read a clause of an action
    it has no frame for ("go to the hall and lock the door": robocmd.nlu.grammar_nlu, ``unable``); [] otherwise. The
    decoder would read those words as a frame of another action, and a robot that does what it was not asked is
    worse than one that says no; it may still correct the elements of the frames the grammar has.

    Example: invents({"command": {"frames": [{"frame": "Motion"}, {"frame": "Closure"}]}},
                     {"command": {"frames": [{"frame": "Motion"}]}, "unable": [{"text": "lock the door"}]})
             == ["Closure"]
    """
    if not parse.get("unable") or is_failure(parse) or is_failure(reply):
        return []
    extra = Counter(f["frame"] for f in reply["command"]["frames"]) - Counter(f["frame"] for f in parse["command"]["frames"])
    return sorted(extra.elements())


def drops_a_frame(reply: dict, parse: dict) -> bool:
    """Whether the decoder's command keeps some of the grammar's frames and drops another: its frames are fewer, and
    each is one of the grammar's ("go to the fireplace, find her and follow her": no Cotheme). A reply of no frame at
    all is the decoder saying "no command", which is its to say.

    Example: drops_a_frame({"frames": [{"frame": "Motion"}]}, {"frames": [{"frame": "Motion"}, {"frame": "Cotheme"}]})
             is True
    """
    ours, theirs = Counter(f["frame"] for f in reply["frames"]), Counter(f["frame"] for f in parse["frames"])
    return bool(ours) and ours.total() < theirs.total() and all(ours[f] <= theirs[f] for f in ours)


SLIP = "one slip"   # robocmd.nlu.rewording's note of a slip: the words the decoder reads are the lexicon's anyway


def reads_new_words(parse: dict) -> bool:
    """Whether the grammar read words its training never had by their meaning (robocmd.nlu.rewording: a verb by its
    WordNet senses or FrameNet's lexical units, a want of a thing, going with someone), not only a slip of the keys.
    The decoder was trained on the same commands: it has not seen those words either, and its frame for them is a
    guess ("guide tracy to the table" read as Motion, "show peyton the way" as Perception_active).

    Example: reads_new_words({"attempts": [{"kind": "grammar", "reworded": [{"said": "lead", "read_as": "follow",
             "how": "FrameNet: a lexical unit of Cotheme"}]}]}) is True
    """
    return any(not note["how"].startswith(SLIP) for a in parse.get("attempts", []) for note in a.get("reworded", []))


def _frame_names(command: dict) -> list[str]:
    return [f["frame"] for f in command["frames"]]


def _alternatives(parse: dict, power: float) -> dict:
    """The grammar's other readings (robocmd.nlu.grammar_nlu), their confidences on the calibrated scale, for the trace."""
    found = [dict(a, confidence=round(calibrated(a["confidence"], power), 6))
             for step in parse.get("attempts") or [] for a in step.get("alternatives") or []]
    return {"alternatives": found} if found else {}


def side_confidence(answer: dict, power: float) -> float:
    """One side's confidence on the shared (calibrated) scale; a failed output has none: 0."""
    confidence = calibrated(answer.get("confidence"), power)
    return 0.0 if confidence is None or is_failure(answer) else confidence


class GuidedMethod:
    """grammar_nlu and the constrained decoder, with the grammar's parse as the draft; the surer answer wins."""

    def __init__(self, nlu, decoder, grammar_power: float = 1.0, llm_power: float = 1.0,
                 gate: DecoderGate | None = None):
        if grammar_power <= 0 or llm_power <= 0:
            raise ValueError(f"guided: confidence powers must be > 0, got {grammar_power}, {llm_power}")
        self.nlu, self.decoder = nlu, decoder
        self.grammar_power, self.llm_power = grammar_power, llm_power
        self.gate = gate or DecoderGate()

    def predict_many(self, sentences: list[str], maps: list | None = None) -> list[dict]:
        """``maps``: one semantic map (or None) per sentence, for the grammar's side, where the map chooses
        between readings (robocmd.grounding.map_fit); the decoder reads the words alone, as it was trained, or
        with the map line when its adapter was trained with it (robocmd.llm.methods.trained_with_map).
        Only the commands the gate (robocmd.decoder_gate) does not answer reach the decoder, in one batch call;
        the answers come back in input order."""
        maps = maps or [None] * len(sentences)
        parses = self.nlu.predict_many(sentences, maps if any(m is not None for m in maps) else None)
        answers: list[dict | None] = [None] * len(sentences)
        for i, (parse, semantic_map) in enumerate(zip(parses, maps)):
            confidence = side_confidence(parse, self.grammar_power)
            why = self.gate.reason(parse, confidence, semantic_map)
            if why is not None:
                answers[i] = result(parse["output"], parse["command"],
                                    [*parse["attempts"], attempt("gate", parse["output"], None, reason=why,
                                                                 **_alternatives(parse, self.grammar_power))],
                                    confidence * self.gate.confidence_scale)
        todo = [i for i, a in enumerate(answers) if a is None]
        if todo:
            asked = [sentences[i] for i in todo]
            drafts = [parses[i]["output"] for i in todo] if self.decoder.options.draft_hint else None
            notes = map_notes(asked, [maps[i] for i in todo]) if getattr(self.decoder, "map_prompt", False) \
                and any(maps[i] is not None for i in todo) else None
            replies = self.decoder.predict_many(asked, drafts=drafts, **({"notes": notes} if notes else {}))
            for i, reply in zip(todo, replies):
                answers[i] = self._select(parses[i], reply, maps[i])
        return answers  # type: ignore[return-value]

    def _select(self, parse: dict, reply: dict, semantic_map=None) -> dict:
        confidences = {"grammar_nlu": side_confidence(parse, self.grammar_power),
                       "constrained": side_confidence(reply, self.llm_power)}
        agree = not is_failure(parse) and parse["command"] == reply["command"]
        chose = "grammar_nlu" if confidences["grammar_nlu"] > confidences["constrained"] else "constrained"
        fits = None
        if semantic_map is not None and not is_failure(parse) and not is_failure(reply) \
                and not reply["command"]["frames"] and describes_surroundings(parse["command"], semantic_map):
            # the decoder read a description of the robot's surroundings as no command; HuRIC annotates it as one, and
            # the non-commands keep it out (data/noncommands/README.md). Of the 1,305 non-commands, the grammar reads 2
            # as descriptions alone ("my birthday is in june"), neither naming a thing a map holds
            chose = "grammar_nlu"
        elif semantic_map is not None and not agree and not is_failure(parse) and not is_failure(reply) \
                and parse["command"]["frames"] and reply["command"]["frames"] \
                and len(parse["command"]["frames"]) == len(reply["command"]["frames"]):
            # chosen on dev with maps (docs/grounding.md): 47 of 59 against 46 for confidence alone. The fit is a
            # sum over frames, so only answers with as many frames compare: on the CV's out-of-fold train+dev
            # answers 2 won, 0 lost (stages/cv_replay.py)
            fit = MapFit(semantic_map)
            fits = {"grammar_nlu": fit(parse["command"]), "constrained": fit(reply["command"])}
            if fits["grammar_nlu"] != fits["constrained"]:
                chose = max(fits, key=fits.get)
        invented = invents(reply, parse)
        if chose == "constrained" and invented:
            # the grammar read words as an action it has no frame for ("... and lock the door"), and the decoder
            # names a frame the grammar's reading does not have: the decoder may not invent the action
            chose = "grammar_nlu"
        if chose == "constrained" and not is_failure(parse) and reads_new_words(parse) \
                and _frame_names(reply["command"]) != _frame_names(parse["command"]):
            # the grammar read words HuRIC never had by their meaning; the decoder may correct the elements of its
            # frames, not the frames (GPSR's train split: guided's right action 0.845 -> 0.879; no HuRIC command of
            # the CV's 656 is reworded, out of fold)
            chose = "grammar_nlu"
        if chose == "constrained" and not is_failure(parse) and not is_failure(reply) \
                and drops_a_frame(reply["command"], parse["command"]):
            # the decoder kept some of the grammar's frames and dropped another, whose clause the grammar read. Out of
            # fold on the 590 train and dev commands, with and without the map: 1 won, 0 lost ("please find me the
            # black cushion which is on the bed"); GPSR's train split: right action +2, named things kept +1
            chose = "grammar_nlu"
        if chose == "constrained" and not is_failure(parse) and not any(a.get("error") for a in parse["attempts"]) \
                and extends(parse["command"], reply["command"]):
            # the decoder dropped words that the grammar's whole parse reads into its elements ("go quickly to the
            # corner": no Manner); HuRIC annotates every word of a span. Out of fold on the 590 train and dev
            # commands, with the map: 3 commands changed, 2 won, 0 lost (stages/cv_replay.py)
            chose = "grammar_nlu"
        winner = parse if chose == "grammar_nlu" else reply
        # each side's trace is kept under its method's name: a grammar no-parse is not a failure of guided
        attempts = [attempt("grammar_nlu", parse["output"],
                            "; ".join(a["error"] for a in parse["attempts"] if a.get("error")) or None,
                            confidence=confidences["grammar_nlu"], **_alternatives(parse, self.grammar_power)),
                    *reply["attempts"],
                    attempt("select", canonical_text(winner["command"]), None, chose=chose, agree=agree,
                            confidences=confidences, **({"map_fit": fits} if fits else {}),
                            **({"invented": invented} if invented else {}))]
        if is_failure(winner):  # both failed: the decoder's fallback stands
            attempts.append(attempt("fallback", None, "neither method gave a valid command"))
        # the answer's confidence: when the two sides agree, their mean; when they differ, half the winner's. On the
        # 5-fold CV the winner of a disagreement is right half the time (106 of 210, against 411 of 446 agreements),
        # and this rule took the pooled cross-fitted ECE from 0.075 to 0.022
        # (scripts/analysis/guided_calibration_designs.py, last in 506882d)
        confidence = (confidences["grammar_nlu"] + confidences["constrained"]) / 2 if agree else confidences[chose] / 2
        answer = result(winner["output"], winner["command"], attempts, confidence)
        return {**answer, "unable": parse["unable"]} if parse.get("unable") else answer


def load_guided(lexicon: str = "data/lexicon.json", grammar: dict | None = None, grammar_power: float = 1.0,
                llm_power: float = 1.0, gate: dict | None = None, **options) -> GuidedMethod:
    """The parser registry's entry point (params.yaml ``infer.guided``): ``lexicon`` and ``grammar`` (NLUParams
    fields) for grammar_nlu, ``grammar_power``/``llm_power`` the two methods' dev-fitted confidence powers,
    ``gate`` the DecoderGate's settings (robocmd.decoder_gate; None: the decoder on every command), and
    the rest robocmd.llm.methods.LLMOptions for the constrained decoder (adapter, batch_size, draft_hint, ...)."""
    decoder_gate = DecoderGate.of(gate)  # before the models load: a typo fails at once
    from robocmd.llm.constrained import load_constrained
    from robocmd.nlu.grammar_nlu import load_grammar_nlu

    if not options.get("adapter"):  # without it the decoder would be the bare base model, far less exact
        raise ValueError("guided needs the constrained decoder's LoRA adapter: pass adapter=DIR (the pipeline's: "
                         "models/adapters/smollm2-lora), or use CommandParser.from_params('guided', 'params.yaml')")

    return GuidedMethod(load_grammar_nlu(lexicon, **(grammar or {})), load_constrained(**options),
                        grammar_power, llm_power, decoder_gate)
