"""Prohibitions: the first test of robocmd.text.speech_act, and the one that wins over every other.

A robot told not to act must not act, whatever else the sentence asks ("leave it, don't touch the glass"), so
``prohibition(words)`` looks for a cue anywhere in the normalized words (robocmd.text.normalize: "do n't"):
"do n't / do not / never", "you must not / should not / ca n't", "stop / quit / avoid / cease ...ing", "refrain
from", "(you 'd) better not", "be careful / make sure / remember / try not to", "make sure you do n't", "i do n't
want you to", "no need to", "under no circumstances", "let 's not", "not allowed to", "no , not the ...". Where
a negation asks for the action it stays a request: "do n't forget to close the window", "why do n't you go".
"""

from __future__ import annotations

from robocmd.text.clause_shape import OBJECT_START, at, clause_start, is_gerund, opening, span
from robocmd.text.word_classes import NEGATIONS, RELATIVES, SAYING, SUBJECT_PRONOUNS

# "be careful not to drop it", "make sure not to", "remember not to": told what not to do
_CAREFUL = frozenset("try careful care sure remember".split())


def prohibition(w: list[str]) -> str | None:
    """The cue of a prohibition anywhere in the sentence, or None.

    Example: prohibition("no no leave it do n't touch the glass".split()) == "do n't";
             prohibition("stop the tap".split()) is None ("stop" + a noun is HuRIC's command)
    """
    first = opening(w)
    for k, word in enumerate(w):
        nxt, nxt2 = at(w, k + 1), at(w, k + 2)
        if word == "do" and nxt in NEGATIONS:
            before = at(w, k - 1)
            if before == "why":
                continue  # "why do n't you go around": HuRIC 3123, a request
            if nxt2 == "you" and at(w, k + 3) in ("think", "know", "want", "like", "remember", "see", "mind"):
                continue  # "do n't you think ..."
            if nxt2 == "forget" or (nxt2 in ("hesitate", "fail") and at(w, k + 3) == "to"):
                continue  # "do n't forget to close the window", "do n't forget the pen" ask for the action
            if before == "you" and at(w, k - 2) in ("sure", "that"):
                return span(w, k - 1, 3)  # "make sure you do n't drop the glass"
            if before in ("i", "we") and nxt2 == "want" and at(w, k + 3) in ("you", "anyone", "anybody"):
                return span(w, k - 1, 6 if at(w, k + 4) == "to" else 5)  # "i do n't want you to go to the kitchen"
            if (before in SUBJECT_PRONOUNS and before != "it") or before in ("you", "if") or before in RELATIVES:
                # ("leave it , do n't touch the glass": "it" ends the clause before)
                # "i do n't know" is not a prohibition; "you do n't need to check" and "we do n't need you to" are
                if nxt2 in ("need", "have") and before in ("you", "we"):
                    return span(w, k - 1, 5 if at(w, k + 3) in ("to", "you") else 4)
                continue
            return span(w, k, 2)
        if word == "never" and clause_start(w, k, first) and nxt not in ("mind", "forget"):
            return "never"
        if word in ("must", "should", "may", "can", "ca", "shall") and nxt in NEGATIONS and \
                (at(w, k - 1) == "you" or (word in ("must", "should") and clause_start(w, k, first))):
            return span(w, k - 1 if at(w, k - 1) == "you" else k, 3 if at(w, k - 1) == "you" else 2)
        if word == "not" and nxt == "allowed" and nxt2 == "to":
            return "not allowed to"
        if word == "not" and nxt == "to" and (at(w, k - 1) in SAYING or at(w, k - 2) in SAYING
                                              or at(w, k - 1) in _CAREFUL):
            return span(w, k - 2 if at(w, k - 2) in SAYING else k - 1, 4 if at(w, k - 2) in SAYING else 3)
        if word == "no" and nxt in ("need", "more") and (nxt == "need" or is_gerund(nxt2)):
            return span(w, k, 2)
        if word == "under" and nxt == "no" and nxt2 == "circumstances":
            return "under no circumstances"
        if word == "let" and nxt in ("'s", "us") and nxt2 == "not":
            return span(w, k, 3)
        if word in ("stop", "quit", "avoid", "cease") and is_gerund(nxt) and clause_start(w, k, first):
            return span(w, k, 2)
        if word == "refrain" and nxt == "from":
            return span(w, k, 2)
        if word == "better" and nxt in NEGATIONS and (at(w, k - 1) in ("you", "'d", "had") or clause_start(w, k, first)):
            return span(w, k, 2)  # "you 'd better not touch my laptop"
        if word == "not" and nxt in OBJECT_START and nxt != "now" and (k == first or at(w, k - 1) == "no"):
            return span(w, k, 2)  # "no , not the red mug": a correction that calls the action off
    return None
