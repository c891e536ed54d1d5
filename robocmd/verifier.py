"""The verifier: how likely guided's answer is right, from what its confidence does not hold.

guided's confidence is one number from its two sides (robocmd.guided). Some of its errors are confident: a reading
that leaves the Goal out, an Agent of no noun, a verb the lexicon never saw. The verifier reads the whole trace of a
result (the attempts, the groundings, the words) into a fixed vector (``features``) and scores it with a logistic
regression trained out of fold on the CV's answers (stage cv_verifier, stages/_verifier.py): the probability that
the answer's frames are right. Its score replaces confidence in the act-or-ask threshold (robocmd.policy, form
"threshold").

    >>> verifier = Verifier.load("models/verifier.json", lexicon="data/lexicon.json")   # doctest: +SKIP
    >>> verifier.score(parser.predict_many(["take the mug"], [robot_map])[0])      # doctest: +SKIP
    0.93

The features (``FEATURES``; each bounded, so that one odd command cannot move the score without end):
- the two sides: whether they agree, each side's calibrated confidence, whether the decoder chose, whether the
  gate answered with the grammar alone (robocmd.decoder_gate), whether the grammar's parse was partial;
- the decoder's least likely free token and its whole reply's probability (robocmd.llm.constrained's trace);
- with the map: how much better it fits the answer than the other side (guided's map fit, where the sides
  disagreed), the share of referents grounded, how many are absent or ambiguous, pronouns of no antecedent
  (robocmd.reading_words.unresolved_pronouns);
- the words: the share of the sentence's nouns the reading holds (robocmd.reading_words.read_share), the content
  words left out of every element (robocmd.reading_words.left_out), the words the lexicon has never seen;
- the shape: frames, elements against the frame's usual count in the lexicon (element_sets), element sets the
  lexicon never saw with the frame, how often the sentence's verb evoked the frame in training, the words of a
  person ("me", "you") in no element;
- the other readings: how many, and the confidence of the best one that is not the answer.
The model is a JSON file of coefficients: scoring is a dot product, no scikit-learn at run time.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from robocmd.language.command import canonical_text
from robocmd.reading_words import left_out, read_share, unresolved_pronouns

FEATURES = ("confidence", "gated", "agree", "grammar_confidence", "decoder_confidence", "chose_decoder",
            "grammar_partial", "decoder_min_token", "decoder_sequence", "map_fit", "grounded_share", "absent",
            "ambiguous", "pronouns", "read_share", "left_out", "unknown_words", "frames", "element_gap",
            "element_gap_abs", "set_unseen", "verb_frame_share", "person_words_out", "readings", "second_score")
VERSION = 2
CAP = 3  # counts are capped: "three or more" words left out is as bad as it gets


class Vocabulary:
    """What the lexicon knows (robocmd.nlu.lexicon): its words (verbs and the words seen in element spans), the frames
    each verb evoked, each frame's element sets and their usual number of elements (the mean over its
    element_sets). Without a lexicon: nothing unknown."""

    def __init__(self, lexicon: dict | None = None):
        lexicon = lexicon or {}
        self.verbs = lexicon.get("verbs", {})
        self.words = frozenset(w for verb in self.verbs for w in verb.split()) | frozenset(lexicon.get("span_words", {}))
        self.sets = lexicon.get("element_sets") or {}
        self.usual = {}
        for frame, sets in (lexicon.get("element_sets") or {}).items():
            total = sum(sets.values())
            if total:
                self.usual[frame] = sum(len([e for e in key.split("|") if e]) * n for key, n in sets.items()) / total

    @classmethod
    def of(cls, lexicon: str | Path | dict | None) -> Vocabulary:
        if lexicon is None or isinstance(lexicon, dict):
            return cls(lexicon)
        from robocmd.nlu.lexicon import load_lexicon
        return cls(load_lexicon(lexicon))

    def unknown(self, sentence: str) -> int:
        return sum(w not in self.words for w in sentence.split()) if self.words else 0

    def set_unseen(self, command: dict) -> float:
        """The share of the frames whose set of elements the lexicon never saw with that frame."""
        frames = [f for f in command["frames"] if f["frame"] in self.sets]
        return sum("|".join(sorted(f["elements"])) not in self.sets[f["frame"]] for f in frames) / len(frames) \
            if frames else 0.0

    def verb_frame_share(self, command: dict, sentence: str) -> float:
        """Per frame, the largest share of a sentence word's training frames that are this frame (the verb that
        evoked it, read as this frame that often); the mean over the frames; 0 where no word evoked it."""
        words = sentence.split()
        shares = []
        for frame in command["frames"]:
            best = 0.0
            for w in words:
                counts = self.verbs.get(w)
                if counts and frame["frame"] in counts:
                    best = max(best, counts[frame["frame"]] / sum(counts.values()))
            shares.append(best)
        return sum(shares) / len(shares) if shares else 0.0


def _attempt(result: dict, kind: str) -> dict | None:
    return next((a for a in result.get("attempts") or [] if a.get("kind") == kind), None)


def _map_fit(select: dict | None) -> float:
    """The answer's map fit as guided computed it where its two sides disagreed with a map (robocmd.guided), less the
    other side's: how much better the map fits the answer; 0 where it did not (the sides agree, or no map)."""
    fits = (select or {}).get("map_fit")
    if not fits:
        return 0.0
    chose = select.get("chose") or "grammar_nlu"
    other = "constrained" if chose == "grammar_nlu" else "grammar_nlu"
    return float(fits.get(chose, 0) - fits.get(other, 0))


PERSON_WORDS = frozenset({"me", "you", "us", "him", "her", "them"})


def _person_words_out(command: dict, sentence: str) -> int:
    """The words of a person ("me", "you") the sentence says and no element holds: HuRIC annotates them in some
    frames only (the taxonomy's "pronoun, me/you" errors)."""
    said = {w for f in command["frames"] for v in f["elements"].values() for x in (v if isinstance(v, list) else [v])
            for w in x.split()}
    return sum(w in PERSON_WORDS and w not in said for w in sentence.split())


def _other_readings(result: dict, command: dict, grammar: dict | None, select: dict | None) -> list[float]:
    """The confidences of the readings the trace holds besides the answer: the other side where the two disagree,
    the grammar's other readings. Read from the texts as written (no parse: the verifier must stay cheap)."""
    answer = canonical_text(command)
    others = []
    if select and not select.get("agree"):
        chose = select.get("chose") or "grammar_nlu"
        other = "constrained" if chose == "grammar_nlu" else "grammar_nlu"
        others.append(float((select.get("confidences") or {}).get(other) or 0.0))
    for alternative in (grammar or {}).get("alternatives") or []:
        if alternative.get("output") != answer:
            others.append(float(alternative.get("confidence") or 0.0))
    return others


def features(result: dict, vocabulary: Vocabulary | None = None) -> list[float]:
    """The result's vector, in the order of ``FEATURES`` (module docstring). ``result``: a parser result (or a
    predictions row) of guided; another method's has no sides (their features read 0); a failed one (command
    None) counts as no frames. With a map, the result's grounding (``references``) is read."""
    vocabulary = vocabulary or Vocabulary()
    command = result.get("command") or {"frames": []}
    command = {"frames": command.get("frames") or []}
    sentence = result.get("stripped") or result.get("normalized") or result.get("sentence") or ""
    select, decoder = _attempt(result, "select"), _attempt(result, "constrained")
    grammar = _attempt(result, "grammar_nlu")
    gated = _attempt(result, "gate") is not None
    confidence = float(result.get("confidence") or 0.0)
    sides = (select or {}).get("confidences") or {}
    grammar_confidence = float(sides.get("grammar_nlu") or 0.0) if select else \
        float(result.get("raw_confidence") or confidence) if gated else 0.0
    refs = result.get("references") or []
    grounded = sum(r.get("status") == "grounded" for r in refs)
    usual = [len(f["elements"]) - vocabulary.usual[f["frame"]] for f in command["frames"] if f["frame"] in vocabulary.usual]
    others = _other_readings(result, command, grammar, select)
    values = {
        "confidence": confidence,
        "gated": float(gated),
        "agree": float(bool(select and select.get("agree"))),
        "grammar_confidence": grammar_confidence,
        "decoder_confidence": float(sides.get("constrained") or 0.0),
        "chose_decoder": float(bool(select and select.get("chose") == "constrained")),
        "grammar_partial": float(bool(grammar and grammar.get("error"))),
        "decoder_min_token": float((decoder or {}).get("p_min_token") or 0.0),
        "decoder_sequence": float((decoder or {}).get("p_sequence") or 0.0),
        "map_fit": max(-CAP, min(CAP, _map_fit(select))),
        "grounded_share": grounded / len(refs) if refs else 1.0,
        "absent": float(min(CAP, sum(r.get("status") == "absent" for r in refs))),
        "ambiguous": float(min(CAP, sum(r.get("status") == "ambiguous" for r in refs))),
        "pronouns": float(min(CAP, len(unresolved_pronouns(command, refs, sentence)))) if "references" in result else 0.0,
        "read_share": read_share(command, sentence) if command["frames"] else 0.0,
        "left_out": float(min(CAP, len(left_out(command, sentence)))) if command["frames"] else 0.0,
        "unknown_words": float(min(CAP, vocabulary.unknown(sentence))),
        "frames": float(min(CAP, len(command["frames"]))),
        "element_gap": max(-CAP, min(CAP, sum(usual))),
        "element_gap_abs": min(CAP, sum(abs(u) for u in usual)),
        "set_unseen": vocabulary.set_unseen(command),
        "verb_frame_share": vocabulary.verb_frame_share(command, sentence),
        "person_words_out": float(min(CAP, _person_words_out(command, sentence))),
        "readings": float(min(5, 1 + len(others))),
        "second_score": max(others, default=0.0),
    }
    return [float(values[name]) for name in FEATURES]


class Verifier:
    """A trained verifier (its artefact: ``save``/``load``): ``score(result)`` is the probability that the
    answer's frames are right, in about 0.1 ms (a dot product over ``features``)."""

    def __init__(self, model: dict, vocabulary: Vocabulary | None = None):
        if model.get("version") != VERSION or list(model.get("features", [])) != list(FEATURES):
            raise ValueError(f"verifier: the artefact's features {model.get('features')} (version "
                             f"{model.get('version')}) are not this code's {list(FEATURES)} (version {VERSION}); "
                             "train it again: dvc repro cv/dvc.yaml:cv_verifier")
        self.model = model
        self.mean, self.scale = model["mean"], model["scale"]
        self.coef, self.intercept = model["coef"], model["intercept"]
        self.threshold = model.get("threshold")
        self.vocabulary = vocabulary or Vocabulary()

    @classmethod
    def load(cls, path: str | Path, lexicon: str | Path | dict | None = None) -> Verifier:
        path = Path(path)
        try:
            model = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as err:
            raise ValueError(f"verifier: {path}: not a verifier artefact ({err}); make it with "
                             "dvc repro cv/dvc.yaml:cv_verifier") from None
        return cls(model, Vocabulary.of(lexicon))

    def score_vector(self, x: list[float]) -> float:
        z = self.intercept + sum(c * (v - m) / s for c, v, m, s in zip(self.coef, x, self.mean, self.scale))
        return 1.0 / (1.0 + math.exp(-max(-50.0, min(50.0, z))))

    def score(self, result: dict) -> float:
        return round(self.score_vector(features(result, self.vocabulary)), 6)
