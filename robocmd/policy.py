"""Act or ask: the robot acts on a reading only when it is sure enough of it; else it asks, in plain words.

Two forms (``ActOrAsk.form``), ranked on the CV's out-of-fold answers (stage cv_verifier, docs/trust.md):

- "threshold" (the shipped one): act when the answer's score reaches ``threshold``, the score being the verifier's
  (robocmd.verifier: what confidence does not hold, trained out of fold) or else the calibrated confidence, and the
  answer leaves no content word out of every element (robocmd.reading_words.left_out). Below it, ask
  (``threshold_decision``): where guided's two sides disagree and both reach ``offer_min``, offer both ("Should I
  bring the book to the kitchen, or grab the book that is in the kitchen?"); else offer the best reading to confirm
  ("Should I bring the book to the kitchen?"), and after a "no" the other side's, then ask to say it again; with
  nothing to offer, ask to say it again.
- "reading_sets": every reading a result holds (guided's two sides, the grammar's other readings: ``readings``),
  scored on one scale (the calibrated confidence its source gave it, times the share of the sentence's nouns it
  holds). The set is every reading whose score reaches the threshold: one, the answer: act; several: ask to choose
  (at most three); one with frames beside none: confirm; none: say it again.

The threshold is chosen by conformal risk control on the CV's out-of-fold answers (``risk_threshold``). In both
forms, a reading of no frames (not a command, a prohibition) is never offered, and an answer of no frames is never
questioned: the robot does nothing, as before. A reading whose element holds no noun where the element names a thing
("maybe possibly" as an Agent) is not offered. A pronoun of no antecedent ("put it on the table") is a question first
(robocmd.word_questions). The reading question comes before a referent question ("Which mug?"): which things a command
names depends on its reading, so the referent is asked once the reading is known (``take_answer`` settles the chosen
reading against the map, and a referent question may follow).

``ActOrAsk(enabled=False)`` (params.yaml ``trust.policy.<method>``) leaves every result as the method gave it.
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.language.command import CommandError, canonical_text, validate
from robocmd.language.reading_answer import read_reading_answer
from robocmd.language.realize import question, realize, still, still_question
from robocmd.reading_words import left_out, offerable, read_share
from robocmd.text.answer_words import NEGATIONS, answer_words
from robocmd.text.unable import statement
from robocmd.word_questions import take_pronoun_answer, word_questions

MAX_OFFERED = 3
FORMS = ("threshold", "reading_sets")
REPEAT = {"reason": "repeat", "question": "Sorry, I am not sure what you want me to do. Could you say it again?",
          "readings": [], "asked": 1}


@dataclass(frozen=True)
class ActOrAsk:
    """params.yaml ``infer.<method>.policy``."""

    enabled: bool = False
    threshold: float | None = None   # form "threshold": the answer's score to act; "reading_sets": a reading's to be
                                     # in the set; None: off
    form: str = "threshold"          # FORMS (module docstring); the CV ranks them (stages/_trust.py, docs/trust.md)
    offer_min: float = 0.0           # form "threshold": the side confidence a reading needs to be offered
    verifier: str | None = None      # form "threshold": the verifier's artefact (robocmd.verifier), whose score the
                                     # threshold reads; None: the answer's calibrated confidence

    @classmethod
    def of(cls, options: dict | None) -> ActOrAsk:
        options = dict(options or {})
        unknown = set(options) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"policy: unknown key(s) {sorted(unknown)}; the keys are {sorted(cls.__dataclass_fields__)}")
        policy = cls(**options)
        if policy.form not in FORMS:
            raise ValueError(f"policy.form must be one of {list(FORMS)}, got {policy.form!r}")
        if not 0.0 <= policy.offer_min <= 1.0:
            raise ValueError(f"policy.offer_min must be between 0 and 1, got {policy.offer_min}")
        if policy.threshold is not None and not 0.0 <= policy.threshold <= 1.0:
            raise ValueError(f"policy.threshold must be between 0 and 1 (or null: off), got {policy.threshold}")
        return policy

    @property
    def active(self) -> bool:
        return self.enabled and self.threshold is not None


def _frames(text) -> dict | None:
    """The frames of a reading's text, or None when it is no valid command."""
    if not isinstance(text, str):
        return None
    try:
        return {"frames": validate(text)["frames"]}
    except (CommandError, TypeError, ValueError):
        return None


def readings(result: dict) -> list[dict]:
    """Every reading a result holds: [{"command": {"frames"}, "score", "sources"}], the best first; the answer's
    frames first among equal scores. Sources: the answer, the grammar's parse and its other readings, the decoder's
    reply (robocmd.guided's trace)."""
    found: dict[str, dict] = {}

    def add(command: dict | None, score, source: str) -> None:
        if command is None or score is None:
            return
        key = canonical_text(command)
        entry = found.setdefault(key, {"command": command, "score": 0.0, "sources": []})
        entry["score"] = max(entry["score"], float(score))
        entry["sources"].append(source)

    answer = result.get("command")
    add({"frames": answer["frames"]} if answer else None, result.get("confidence") or 0.0, "answer")
    select = next((a for a in result.get("attempts", []) if a.get("kind") == "select"), None)
    for step in result.get("attempts", []):
        kind = step.get("kind")
        if kind == "grammar_nlu" or kind == "gate":
            if kind == "grammar_nlu":
                add(_frames(step.get("output")), step.get("confidence"), "grammar_nlu")
            for other in step.get("alternatives") or []:
                add(_frames(other.get("output")), other.get("confidence"), "grammar_nlu reading")
        elif kind == "constrained" and select is not None and step.get("output") is not None:
            add(_frames(step.get("output")), (select.get("confidences") or {}).get("constrained"), "constrained")
    sentence = result.get("stripped") or result.get("normalized") or ""
    for entry in (e for e in found.values() if e["command"]["frames"]):  # what a reading leaves unread counts
        entry["score"] = round(entry["score"] * read_share(entry["command"], sentence), 6)
    return sorted(found.values(), key=lambda r: (-r["score"], "answer" not in r["sources"]))


def reading_set(ranked: list[dict], threshold: float) -> list[dict]:
    return [r for r in ranked if r["score"] >= threshold]


def offered_readings(ranked: list[dict], threshold: float) -> list[dict]:
    """The readings of the set a question may offer: with frames, every thing-naming element holding a noun."""
    return [r for r in reading_set(ranked, threshold) if r["command"]["frames"] and offerable(r["command"])]


def decision(result: dict, policy: ActOrAsk, ranked: list[dict] | None = None) -> str:
    """"act", "choose" (several readings), "confirm" (one reading with frames beside none), "repeat" (an empty set),
    or "none" (the answer has no frames: nothing to act on, nothing to ask). ``ranked``: ``readings(result)``, when
    the caller has it."""
    answer = result.get("command") or {}
    if not answer.get("frames"):
        return "none"
    ranked = readings(result) if ranked is None else ranked
    kept, offered = reading_set(ranked, policy.threshold), offered_readings(ranked, policy.threshold)
    if not kept or not offered:
        return "repeat"
    if len(kept) == 1:
        return "act" if kept[0]["command"]["frames"] == answer["frames"] else "confirm"
    return "confirm" if len(offered) == 1 else "choose"


def apply(result: dict, policy: ActOrAsk, score: float | None = None, referent: str | None = None) -> dict:
    """The result with the policy's verdict: unchanged when the policy is off or the answer has no frames; else
    ``executable`` false and a reading ``clarification`` when the robot must ask (module docstring), and the
    question that was open kept under ``clarification_after``. First the questions of the reading's words
    (robocmd.word_questions: a pronoun of no antecedent, unless the caller's dialogue gives its ``referent``). Form
    "threshold": ``score`` is the answer's (the verifier's; None: its calibrated confidence)."""
    if not policy.active:
        return result
    result = word_questions(result, referent)
    if policy.form == "threshold":
        verdict, offered = threshold_decision(result, policy, score)
        result = {**result, "score": round(float(score), 6)} if score is not None else result
    else:
        ranked = readings(result)
        verdict = decision(result, policy, ranked)
        offered = [{"command": r["command"], "score": round(r["score"], 6)}
                   for r in offered_readings(ranked, policy.threshold)[:MAX_OFFERED]]
    if verdict in ("none", "act"):
        return {**result, "policy": verdict} if verdict == "act" else result
    sentence = result.get("stripped") or result.get("normalized")
    if verdict == "repeat":
        asked = dict(REPEAT)
    else:  # form "threshold": "no" to a confirmation offers the next reading (take_answer), then asks again
        shown, more = (offered[:1], offered[1:]) if verdict == "confirm" else (offered, [])
        asked = {"reason": "readings", "question": question(shown, sentence), "readings": shown, "asked": 1,
                 **({"more": more} if more else {})}
    return {**result, "executable": False, "clarification": asked, "policy": verdict,
            **({"clarification_after": result["clarification"]} if result.get("clarification") else {})}


def sides(result: dict) -> list[tuple[dict, float]]:
    """guided's two answers with their calibrated confidences, the answer first: [(command, confidence)]; the other
    side only where its frames differ. A gated answer (the grammar's alone) or another method's: the answer alone."""
    answer = {"frames": (result.get("command") or {}).get("frames") or []}
    select = next((a for a in result.get("attempts", []) if a.get("kind") == "select"), None)
    if select is None:
        return [(answer, float(result.get("confidence") or 0.0))]
    confidences = select.get("confidences") or {}
    chose = select.get("chose") or "grammar_nlu"
    other = "constrained" if chose == "grammar_nlu" else "grammar_nlu"
    out = [(answer, float(confidences.get(chose) or 0.0))]
    reply = next((a.get("output") for a in result.get("attempts", []) if a.get("kind") == other), None)
    command = _frames(reply)
    if command is not None and command["frames"] and canonical_text(command) != canonical_text(answer):
        out.append((command, float(confidences.get(other) or 0.0)))
    return out


def threshold_decision(result: dict, policy: ActOrAsk, score: float | None = None) -> tuple[str, list[dict]]:
    """(verdict, readings offered) of form "threshold": "act" when the answer's ``score`` (None: its confidence)
    reaches the threshold and the answer leaves no content word out of every element
    (robocmd.reading_words.left_out); else a question: guided's two sides where they differ and both reach
    ``offer_min`` ("choose"; the one that leaves no word out first), the answer alone ("confirm"), or "repeat" when
    none can be offered. "none": no frames, nothing to ask (a non-command, a prohibition)."""
    answer = result.get("command") or {}
    if not answer.get("frames"):
        return "none", []
    score = float(result.get("confidence") or 0.0) if score is None else float(score)
    sentence = result.get("stripped") or result.get("normalized") or ""
    if score >= policy.threshold and not left_out(answer, sentence):
        return "act", []
    candidates = sorted(((c, p) for c, p in sides(result) if offerable(c)),
                        key=lambda c: bool(left_out(c[0], sentence)))  # stable: the answer first among equals
    said: set[str] = set()  # two readings the realizer says in the same words are one question ("turn right")
    offered = [{"command": command, "score": round(confidence, 6)} for command, confidence in candidates
               if not (realize(command) in said or said.add(realize(command)))]
    if not offered:
        return "repeat", []
    passing = [o for o in offered if o["score"] >= policy.offer_min]
    # both sides pass the lower bar: "which one?"; else the best to confirm, the other kept for a "no"
    return ("choose", passing) if len(passing) > 1 else ("confirm", offered)


def hold_back(result: dict) -> dict:
    """A result with parts the robot cannot do (``unable``: robocmd.text.unable) says so, and acts on none of it until
    the person confirms the rest: not ``executable``; where it has frames, the ``clarification`` "I can't tell her a
    joke. Should I still find the woman in the bathroom?" (reason "unable", the command as its one reading), the
    question open before it kept under ``clarification_after``. A reading question of the policy ("Should I ..., or
    ...?") is asked instead, after the statement. Without ``unable``, the result as it was."""
    parts = result.get("unable")
    if not parts:
        return result
    said = statement(parts)
    frames = (result.get("command") or {}).get("frames")
    if not frames:
        return {**result, "executable": False, "clarification": None}
    asked = result.get("clarification")
    if is_reading_question(result):  # the policy's question: the statement first, "still" in a confirmation
        words = still(asked["question"]) if len(asked.get("readings") or []) == 1 else asked["question"]
        return {**result, "executable": False, "clarification": {**asked, "question": f"{said} {words}"}}
    sentence = result.get("stripped") or result.get("normalized")
    command = {"frames": frames}
    held = {"reason": "unable", "question": f"{said} {still_question([command], sentence)}",
            "readings": [{"command": command, "score": round(float(result.get("confidence") or 0.0), 6)}], "asked": 1}
    return {**result, "executable": False, "clarification": held,
            **({"clarification_after": asked} if asked else {})}


def is_reading_question(result: dict) -> bool:
    asked = result.get("clarification")
    return isinstance(asked, dict) and asked.get("reason") in ("readings", "repeat", "unable")


def take_answer(result: dict, answer, settle=None) -> dict:
    """The result after the person's answer to a reading question: the chosen reading (then ``settle(command)``,
    the grounding against the map, may open a referent question), cancelled (no action), or asked again. Never
    raises. A "repeat" question is answered by a new command: the parser parses it (CommandParser.clarify). To an
    "unable" question (``hold_back``) a yes confirms the part the robot can do, and a no calls it off."""
    asked = result["clarification"]
    offered = asked.get("readings") or []
    read = read_reading_answer(offered, answer) if isinstance(answer, str) else {"kind": "none"}
    if asked.get("reason") == "unable" and read["kind"] == "none" and _says_no(answer):
        read = {"kind": "cancel"}  # "Should I still find the woman?" "no": nothing is done
    answers = [*result.get("answers", []), {"answer": str(answer)[:1000], "kind": read["kind"]}]
    base = {**result, "answers": answers}
    after = base.pop("clarification_after", None)
    if read["kind"] == "chosen" and asked.get("reason") == "unable" and is_reading_question({"clarification": after}):
        return {**base, "clarification": after, "executable": False}  # the policy's question was deferred: ask it
    if read["kind"] == "cancel":
        return {**base, "command": {"frames": []}, "clarification": None, "executable": False, "cancelled": True,
                "references": []}
    if read["kind"] == "chosen":
        command = offered[read["index"]]["command"]
        out = {**base, "command": command, "output": canonical_text(command), "clarification": None,
               "executable": True, "policy": "chosen"}
        return {**out, **settle(command)} if settle is not None else out  # a referent question may follow
    if read["kind"] == "none" and asked.get("reason") == "readings" and len(offered) == 1 and _says_no(answer):
        more = asked.get("more") or []  # "no": the next reading, else say it again
        sentence = result.get("stripped") or result.get("normalized")
        nxt = (dict(asked, readings=more[:1], more=more[1:], question=question(more[:1], sentence)) if more
               else dict(REPEAT))
        return {**base, "clarification": dict(nxt, asked=asked.get("asked", 1) + 1), "executable": False,
                "policy": "confirm" if more else "repeat"}
    missed = "I did not get that." if asked.get("reason") == "unable" else "I did not get which one."
    again = dict(asked, asked=asked.get("asked", 1) + 1,
                 question=f"{missed} {asked['question'].removeprefix(missed + ' ')}" if offered else asked["question"])
    return {**base, "clarification": again, "executable": False}


def _says_no(answer) -> bool:
    """Whether an answer to a yes-or-no question says no ("no", "no thanks", "not now", "no, don't")."""
    words = answer_words(answer)
    return bool(words) and (" ".join(words) in NEGATIONS or words[0] in ("no", "nope", "nah"))


def take_any_answer(result: dict, answer, semantic_map=None, reparse=None) -> dict:
    """The result after the person's answer to whichever question it asks: a reading question here (a "repeat"
    one by ``reparse(answer)``, the parser's parse of the new words), a referent question by
    robocmd.grounding.question. Never raises; a malformed call gets the result back with ``error``."""
    from robocmd.grounding.question import clarify, settle
    from robocmd.language.semantic_map import MapError, SemanticMap

    if isinstance(result, dict) and (result.get("clarification") or {}).get("reason") == "pronoun":
        return take_pronoun_answer(result, answer, semantic_map)
    if not isinstance(result, dict) or not is_reading_question(result):
        return clarify(result, answer, semantic_map)
    if not isinstance(answer, str) or not answer.strip():
        return {**result, "error": f"clarify: the answer is {answer!r}; give the person's words as text"}
    if result["clarification"]["reason"] == "repeat":
        if reparse is None:
            return {**result, "error": "clarify: the robot asked to say the command again: parse the new words "
                                       "(robocmd parse, or CommandParser.clarify)"}
        again = reparse(answer[:10_000])
        return {**again, "answers": [*result.get("answers", []), {"answer": answer[:1000], "kind": "repeated"}]}
    settled = None
    if semantic_map is not None:
        try:
            used = SemanticMap.from_json(semantic_map)
        except MapError as err:
            return {**result, "error": f"clarify: semantic map: {err}"}
        sentence = result.get("normalized", "")
        # the chosen reading, grounded, with the questions of its words (robocmd.word_questions)
        settled = lambda command: word_questions(settle(command, sentence, used), sentence=sentence)
    return take_answer(result, answer, settled)


THRESHOLDS = tuple(k / 100 for k in range(0, 101))  # the grid a threshold is chosen on


def risk_threshold(curve: list[tuple[float, int, int, int]], epsilon: float) -> float | None:
    """The threshold that asks least while the robot's error among the commands it acts on stays within
    ``epsilon``, by conformal risk control on calibration commands (exchangeable with the new ones):
    ``curve`` holds, per threshold t, (t, acted, acted wrong, asked). A threshold qualifies when
    (acted wrong + 1) / (acted + 1) <= epsilon: the new command, had it been among the calibration ones, would have
    been the (acted + 1)-th acted one, wrong at worst; so its chance of being acted on wrongly, given that it is acted
    on, is at most that bound. Among those, the one that asks least (then the lower t). None: no threshold
    qualifies (too few calibration commands for that epsilon, or a method never sure enough).

    Example: [(0.5, 19, 1, 1), (0.7, 15, 0, 5)] at epsilon 0.1: 2/20 = 0.1 qualifies and asks 1: 0.5."""
    if not 0.0 < epsilon < 1.0:
        raise ValueError(f"epsilon must be between 0 and 1, got {epsilon}")
    fine = [(asked, t) for t, acted, wrong, asked in curve if (wrong + 1) / (acted + 1) <= epsilon]
    return min(fine)[1] if fine else None


# ---------------------------------------------------------------- measuring it (stages/cv_report.py, docs/trust.md)


def right_score(result: dict, gold: dict, exact) -> float:
    """The highest score of a reading of ``result`` whose frames are ``gold``'s (``exact(command, gold)``); 0 when no
    reading is right: the conformal calibration's input."""
    return max((r["score"] for r in readings(result) if exact(r["command"], gold)), default=0.0)


def outcome(result: dict, gold: dict, threshold: float, exact, ranked: list[dict] | None = None) -> dict:
    """What the robot does with one command at ``threshold``, and whether it ends right: acted (right or wrong),
    asked with the right reading offered, asked without it, asked to say it again, or nothing (no frames).
    ``ranked``: ``readings(result)``, when the caller has it."""
    ranked = readings(result) if ranked is None else ranked
    verdict = decision(result, ActOrAsk(enabled=True, threshold=threshold, form="reading_sets"), ranked)
    if verdict == "act":
        return {"verdict": verdict, "acted": True, "right": bool(exact(result["command"], gold))}
    if verdict in ("choose", "confirm"):
        offered = offered_readings(ranked, threshold)[:MAX_OFFERED]
        return {"verdict": verdict, "acted": False, "right": any(exact(r["command"], gold) for r in offered)}
    return {"verdict": verdict, "acted": False, "right": False}


def threshold_outcome(result: dict, gold: dict, threshold: float, exact, score: float | None = None,
                      offer_min: float = 0.0) -> dict:
    """``outcome`` under form "threshold" (``score``: the verifier's, None: the confidence): a confirmation ends
    right when the reading it shows is right, a choice when one it offers is."""
    policy = ActOrAsk(enabled=True, threshold=threshold, form="threshold", offer_min=offer_min)
    verdict, offered = threshold_decision(result, policy, score)
    if verdict == "act":
        return {"verdict": verdict, "acted": True, "right": bool(exact(result["command"], gold))}
    shown = offered[:1] if verdict == "confirm" else offered
    return {"verdict": verdict, "acted": False, "right": any(exact(r["command"], gold) for r in shown)}


def summary(outcomes: list[dict]) -> dict:
    """Over commands: the share acted on, the share of those right, the help rate (asked to choose, to confirm or to
    say it again) and the task success after at most one answer (right reading acted on or offered)."""
    n = len(outcomes)
    acted = [o for o in outcomes if o["acted"]]
    helped = [o for o in outcomes if o["verdict"] in ("choose", "confirm", "repeat")]
    return {"commands": n, "acted": len(acted), "acted_rate": round(len(acted) / n, 4) if n else 0.0,
            "acted_right": round(sum(o["right"] for o in acted) / len(acted), 4) if acted else None,
            "acted_wrong": sum(not o["right"] for o in acted),
            "help_rate": round(len(helped) / n, 4) if n else 0.0,
            "asked": {v: sum(o["verdict"] == v for o in outcomes) for v in ("choose", "confirm", "repeat", "none")},
            "success": round(sum(o["right"] for o in outcomes) / n, 4) if n else 0.0}
