"""What the robot cannot do: the parts of a command whose action no frame holds, and a question about the world.

A robot that does something other than what it was told is worse than one that says no (issue 47). The command
language (grammars/actions.yaml) has no frame for telling, answering, counting, describing or performing, nor for
cooking, cleaning or pouring; a decoder given "tell her a joke" that is sure of itself answers with a frame of
another action. So the parser (robocmd.parser) finds those parts first, here, and says them:

- ``UNABLE_VERBS``: the one closed list of English verbs of actions no frame holds, chosen from English (WordNet's
  verb.communication and verb.cognition senses, and the household chores), never from a corpus; none is a verb
  HuRIC annotates with a frame (tests/test_unable.py checks). ``UNABLE_PHRASES``: "let me know", "find out", ...
- ``unable_parts(words)``: where such a verb opens a clause ("tell her a joke", "... and answer her question", "can
  you count the cups", "find someone to answer a question"), the sentence is a question about the world ("how many
  people are in the kitchen", "on the bar, which item is the largest") or tells of someone's question ("tracy has a
  question"), the parts the robot cannot do and the words left for a method: "find a woman in the bathroom and tell
  her a joke" -> "tell her a joke", and "find a woman in the bathroom" for the method. A part runs to the end, or to
  the "and" / "then" (or typed comma) before a clause of another verb ("tell me a joke and bring me a beer").
- ``statement(parts)``: what the robot says, in its own voice: "I can't tell you a joke.", "I can't answer questions."

The words are the parser's (robocmd.text.normalize: lower case, clitics split), after robocmd.text.speech_act: a
prohibition, a report or a question about an action never gets here. A verb counts where it opens a clause, so that a
noun of the same spelling does not ("check the answer machine"): at the start, after a request ("can you"), after
"and" / "then" or a typed comma, as a purpose, or running on with its person object.

Example:
    >>> found = unable_parts("find a woman in the bathroom and tell her a joke".split())
    >>> [p["text"] for p in found.parts], " ".join(found.rest)
    (['tell her a joke'], 'find a woman in the bathroom')
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from robocmd.text.verb_forms import ACTION_VERBS
from robocmd.text.word_classes import AUXILIARIES, CLAUSE_WORDS, DETERMINERS, MODALS, NEGATIONS, PREPOSITIONS, WH_WORDS

# Verbs of actions no frame holds: saying, asking, describing (WordNet verb.communication), counting, working out
# (verb.cognition), performing, and the chores no frame of moving or handling a thing holds (cooking, pouring). None
# is a verb HuRIC annotates with a frame ("show", "read": HuRIC holds neither); "check", "see", "watch", "hand",
# "hold", "lift", "push", "serve", "set" are not here, nor politeness ("thank you"), which asks for nothing.
UNABLE_VERBS = frozenset("""
    tell say answer reply respond ask explain describe detail introduce greet speak talk chat report relay reveal
    disclose inform notify announce state name recite spell read sing whisper shout joke remind warn translate repeat
    list show count calculate compute guess identify dance perform play
    cook bake boil fry chop slice peel stir clean wash wipe dust mop sweep vacuum scrub iron fold tidy pour fill water
    feed fix repair""".split())
UNABLE_PHRASES = {("let", "me", "know"): "let know", ("let", "us", "know"): "let know", ("find", "out"): "find out",
                  ("figure", "out"): "figure out", ("work", "out"): "work out"}   # the words, then the verb they name
# Verbs of handing over, a saying where their object names information, no thing ("give her the time", "provide an
# answer"): the parser says which objects do (``unable_parts``'s ``information``: WordNet's senses of the head).
GIVING_VERBS = frozenset("give provide offer share supply".split())
# Verbs of the list that are also the bare name of a thing in a list ("bring me bread and water", "the name and the
# address"): after "and" such a verb needs a word after it that goes on a clause.
NOUNS_TOO = frozenset("water dust iron list show play dance chat peel stir fold state name detail".split())
# Words that, right after the verb, make it a noun: "the answer is", "a report of".
_NOUN_AFTER = frozenset("is are was were 's 're has have had of can could will would should must".split())

# Requests before the verb: "can you tell me", "i want you to tell me", "why do n't you tell me".
REQUESTS = tuple(tuple(r.split()) for r in (
    "can you", "could you", "would you", "will you", "can u", "could u", "would u", "can you please", "could you please",
    "would you please", "will you please", "please", "i want you to", "i need you to", "i 'd like you to",
    "i would like you to", "i really need you to", "you should", "you must", "you need to", "you have to",
    "why do n't you", "go and", "go", "come and", "now", "also", "just", "first", "then", "and", "and then", "so", "ok",
    "okay", "and also", "robot", "hey", "and please", "then please"))
_REQUESTS_BY_LENGTH = sorted(REQUESTS, key=len, reverse=True)
JOINS = frozenset({"and", "then", "also"})

# A question about the world opens with a wh-word, or with "is" / "are" ("is there milk in the fridge"); these
# openings ask for an action or talk to the robot: suggestions, greetings, exclamations.
QUESTION_OPENERS = WH_WORDS | frozenset({"whats", "wheres", "whos", "hows", "is", "are", "am"})
SUGGESTIONS = (("why", "do", "n't"), ("why", "not"), ("how", "about"), ("what", "about"), ("what", "if"),
               ("how", "are", "you"), ("how", "'s", "it"), ("how", "do", "you", "do"), ("what", "'s", "up"),
               ("how", "r", "u"), ("how", "are", "u"), ("what", "a"), ("what", "an"))
# A question after a place said first ("on the bar, which item is the largest?"), or after a comma: these open it
# (not "where" or "who", which open a relative clause as often: "the room where the sink is").
LATER_QUESTIONS = (("which",), ("how", "many"), ("how", "much"), ("what", "is"), ("what", "are"), ("what", "'s"),
                   ("whats",))
FRONT_PREPOSITIONS = PREPOSITIONS | frozenset({"atop", "among", "amongst", "inside"})
# Words that ask a question without its form: "i want to know which objects are the smallest".
ASKING = tuple(tuple(a.split()) for a in (
    "i want to know", "i need to know", "i 'd like to know", "i would like to know", "i wonder", "do you know",
    "i wanna know"))

PERSONS = frozenset("me us him her them".split())
# Words before a verb that make it no imperative: its subject, "to", a modal, a negation, a determiner, a causative.
_NOT_BEFORE = (DETERMINERS | MODALS | NEGATIONS | PERSONS | frozenset(
    "i we you they he she it to do does did not let make help watch hear see saw will that which who".split()))
_INFINITIVE = MODALS | frozenset({"to", "can", "cannot"})   # before a verb that is no imperative
# Words before "to" that make "to VERB" their complement, not a purpose: "i want to read", "how to say".
_CONTROL = frozenset("want wants wanted wanna need needs needed like love hate prefer have has had got going gonna "
                     "ought able how what where when whether which who try tried trying used supposed about ready "
                     "told asked allowed remember forget forgot time way learn learned decided plan hope".split())

# Verbs whose object does what "to" says: "get the kids to say hello", "i want him to answer" (no purpose).
_OBJECT_CONTROL = frozenset("get got ask asked tell told want wants need needs like force allow let help remind expect "
                            "teach invite persuade convince order wait cause make".split())

# The robot's voice: the person's words about the person and the robot, turned round (the realizer's too). Saying
# what it cannot do, the robot also turns "we" round, and says "you" as "me" or "I" by its place (robot_voice).
VOICE = {"me": "you", "my": "your", "mine": "yours", "myself": "yourself", "i": "you", "you": "me",
         "your": "my", "yours": "mine", "yourself": "myself", "us": "you", "our": "your", "ours": "yours"}
_TURN = {**VOICE, "we": "you", "ourselves": "yourselves"}
_BE_AFTER_I = {"are": "am", "'re": "'m", "were": "was"}       # you are -> I am
_BE_AFTER_YOU = {"am": "are", "'m": "'re", "was": "were"}     # i am -> you are
QUESTION_STATEMENT = "I can't answer questions."


@dataclass(frozen=True)
class Unable:
    """The parts of a sentence the robot cannot do (``parts``: [{"kind", "verb", "text", "statement"}], in order),
    and the words left for a method (``rest``: [] when nothing is left to do)."""

    parts: list[dict]
    rest: list[str]


def unable_parts(words: list[str], doable: frozenset[str] = ACTION_VERBS, breaks: frozenset[int] = frozenset(),
                 information: Callable[[list[str]], bool] | None = None) -> Unable | None:
    """The parts of ``words`` that the robot cannot do, and the rest (module docstring); None when there is none.

    ``doable``: the verbs of actions a frame holds (the parser passes robocmd.text.verb_forms.ACTION_VERBS and the
    verbs of grammars/frame_verbs.tsv): a part ends at "and" / "then" before one of them, or before a run-on clause
    it opens ("what is on the table bring it to me"). ``breaks``: the indices of the words a typed comma or full
    stop follows (the normalized words hold none): a clause may open after one. ``information``: whether a noun
    phrase names information ("the time"), which a verb of GIVING_VERBS then says ("give her the time"); None: none.
    Example: unable_parts("check the answer machine".split()) is None
    """
    words = [str(w) for w in words]
    spans: list[tuple[int, int, int, str, str]] = []   # (start, first word said, end, kind, verb)
    k, opener = _question_start(words, breaks)
    if k is not None:
        spans.append((k, k, _part_end(words, opener + 1, doable, breaks), "question", "answer"))
    i = spans[0][2] if spans else 0
    while i < len(words):
        verb, length = _verb_at(words, i)
        if verb is None and information is not None and _gives_information(words, i, information):
            verb, length = words[i], 1
        if verb == "show" and _shows_the_way(words, i):
            verb = None   # guiding: a frame holds it (robocmd.nlu.rewording)
        opens = verb is not None and _opens_clause(words, i, length, verb, breaks)
        purpose = verb is not None and not opens and _purpose(words, i)
        cause = None if verb is None or opens or purpose else _causative(words, i, breaks)
        if opens or purpose or cause is not None:
            end = _part_end(words, i + length, doable, breaks)
            start = cause if cause is not None else i - purpose
            spans.append((start, i if purpose else start, end, "action", verb))
            i = end
        elif (later := bool(i) and (i - 1) in breaks and _later_question(words, i)) or _has_a_question(words, i):
            # "go to the kitchen, how many cups are there"; "tracy is in the hall and has a question", from its start
            start = i if later else max([b + 1 for b in breaks if b < i] + [spans[-1][2] if spans else 0])
            end = _part_end(words, i + 1, doable, breaks)
            spans.append((start, start, end, "question", "answer"))
            i = end
        else:
            i += 1
    if not spans:
        return None
    parts = [unable_part(words[said:e], kind, verb) for _, said, e, kind, verb in spans]
    return Unable(parts, _rest(words, [(s, e) for s, _, e, _, _ in spans]))


def unable_part(words: list[str], kind: str = "action", verb: str | None = None) -> dict:
    """One part the robot cannot do: {"kind": "action" or "question", "verb", "text", "statement"}; ``words`` are the
    clause's, its verb first (robocmd.nlu.grammar_nlu gives the clause of a verb its grammar has no frame for).

    Example: unable_part("clean the mirror".split())["statement"] == "I can't clean the mirror."
    """
    said = QUESTION_STATEMENT if kind == "question" else f"I can't {robot_voice(words)}."
    return {"kind": kind, "verb": verb or (words[0] if words else ""), "text": " ".join(words), "statement": said}


def statement(parts: list[dict]) -> str:
    """What the robot says it cannot do, in one line: "I can't tell you a joke or sing a song." (a question about
    the world: "I can't answer questions.").

    Example: statement([{"kind": "action", "text": "tell me a joke"}, {"kind": "action", "text": "sing"}])
             == "I can't tell you a joke or sing."
    """
    actions = [robot_voice(p["text"].split()) for p in parts if p.get("kind") != "question"]
    said = [f"I can't {' or '.join(actions)}."] if actions else []
    if any(p.get("kind") == "question" for p in parts):
        said.append(QUESTION_STATEMENT)
    return " ".join(said)


def robot_voice(words: list[str]) -> str:
    """The person's words in the robot's mouth: "me" is "you", "yourself" is "myself", "you are" is "I am"; the
    clitics joined again ("what 's" -> "what's"); "I" capitalized.

    Example: robot_voice("tell me where you left my keys".split()) == "tell you where I left your keys"
    """
    out: list[str] = []
    for k, word in enumerate(words):
        before = words[k - 1] if k else ""
        after = words[k + 1] if k + 1 < len(words) else ""
        if word == "you":
            # the object of a verb or a preposition is "me"; a subject ("where you are", "what do you think") is "I"
            is_object = before in PREPOSITIONS or before in UNABLE_VERBS or before in ACTION_VERBS
            out.append("me" if is_object else "I")
        elif word in _TURN:
            out.append(_TURN[word])
        elif word in _BE_AFTER_I and (before == "you" or after == "you") and out[-1:] != ["me"]:
            out.append(_BE_AFTER_I[word])
        elif word in _BE_AFTER_YOU and (before in ("i", "we") or after in ("i", "we")):
            out.append(_BE_AFTER_YOU[word])
        else:
            out.append(word)
    text = ""
    for word in out:
        text += word if text and (word.startswith("'") or word == "n't") else f" {word}"
    return text.strip()


# ---------------------------------------------------------------- where a part opens and ends


def _verb_at(words: list[str], i: int) -> tuple[str | None, int]:
    """The unable verb (a phrase's name) that ``words[i]`` begins, and its length in words; (None, 0) if none."""
    for phrase, name in UNABLE_PHRASES.items():
        if tuple(words[i:i + len(phrase)]) == phrase:
            return name, len(phrase)
    return (words[i], 1) if words[i] in UNABLE_VERBS else (None, 0)


def _gives_information(words: list[str], i: int, information: Callable[[list[str]], bool]) -> bool:
    """Whether ``words[i]`` is a verb of GIVING_VERBS whose object, after whom it is given to, names information: "give
    her the time", "provide self facts"; not "give me the cup", nor "give it to me" (a thing said before)."""
    if words[i] not in GIVING_VERBS:
        return False
    k = i + 1 + (i + 1 < len(words) and words[i + 1] in PERSONS)
    k += 2 * (words[k:k + 1] in (["with"], ["to"]) and k + 1 < len(words) and words[k + 1] in PERSONS)  # share with me
    if words[k:k + 1] in (["how"], ["where"], ["when"], ["why"], ["whether"]):
        return True   # an indirect question: "share with me how many cups there are"
    end = next((e for e in range(k, len(words)) if words[e] in PREPOSITIONS | JOINS | PERSONS), len(words))
    return k < end and words[k] not in _STANDS_FOR_A_THING and information(words[k:end])


_STANDS_FOR_A_THING = frozenset("it this that these those one ones some something anything everything".split())


def _shows_the_way(words: list[str], i: int) -> bool:
    """ "show her the way to the door", "show jordan to the sofa", "show him where the sink is": to show someone (not
    the speaker) a way or a place is to guide them, which Cotheme holds; "show me the red cups" is no action."""
    person, after = (words[i + 1], words[i + 2:]) if i + 2 < len(words) else ("", [])
    if not person or person in ("me", "us") or person in DETERMINERS - PERSONS or person in PREPOSITIONS:
        return False
    return after[:2] == ["the", "way"] or after[0] in ("to", "where", "around")


def _request_start(words: list[str], i: int, breaks: frozenset[int] = frozenset()) -> int:
    """Where the requests and joins right before ``i`` begin ("go to the kitchen AND CAN YOU tell me"); they stop at
    a typed comma or full stop."""
    j = i
    while j > 0 and (j - 1) not in breaks:
        for request in _REQUESTS_BY_LENGTH:
            if j - len(request) >= 0 and tuple(words[j - len(request):j]) == request \
                    and not any(k in breaks for k in range(j - len(request), j - 1)):
                j -= len(request)
                break
        else:
            break
    return j


def _opens_clause(words: list[str], i: int, length: int, verb: str, breaks: frozenset[int]) -> bool:
    """Whether the unable verb at ``i`` is an imperative that opens a clause (module docstring)."""
    after = words[i + length] if i + length < len(words) else ""
    if after in _NOUN_AFTER:
        return False  # "the answer is", "water is wet"
    before = words[i - 1] if i else ""
    opened = _request_start(words, i, breaks)
    if opened == 0 or (opened - 1) in breaks:
        # the sentence's start, or a typed comma's ("get tracy, speak about yourself"), after requests if any
        return not (opened and verb in NOUNS_TOO and not after)
    if any(words[k] in CLAUSE_WORDS and words[k] not in ("no", "robot") for k in range(opened, i)):
        if opened > 1 and words[opened - 1] in UNABLE_VERBS | ACTION_VERBS and words[opened - 2] in _INFINITIVE:
            return False  # "a robot that can cook and clean", "i want to cook and clean": the verbs of one clause
        # "... and answer her question", "... then say the date"; a noun too needs a clause after it, so that
        # "bring me bread and water" keeps its water
        return not (verb in NOUNS_TOO and (not after or after in CLAUSE_WORDS or after in PREPOSITIONS))
    # running on without "and": its person object tells the verb ("from the word in the bedroom tell me the name");
    # not after a subject ("i", "the kids": a plural noun)
    return bool(i) and before not in _NOT_BEFORE and not before.endswith("s") and after in PERSONS \
        and verb not in NOUNS_TOO


def _purpose(words: list[str], i: int) -> bool:
    """Whether the unable verb at ``i`` is a purpose after a clause of the robot's: "find someone in the bathroom to
    answer a question", not a complement ("i want to read", "how to say", "tell him to answer")."""
    if i < 3 or words[i - 1] != "to" or words[i - 2] in _CONTROL or words[i - 2] in UNABLE_VERBS | ACTION_VERBS:
        return False
    return words[i] not in NOUNS_TOO and not any(w in UNABLE_VERBS or w in _OBJECT_CONTROL for w in words[:i - 1])


def _causative(words: list[str], i: int, breaks: frozenset[int]) -> int | None:
    """Where "have" / "make" / "get" opens a clause that has someone do the unable verb at ``i`` ("find the bathroom
    and have tracy answer a question"), or None."""
    if words[i] in NOUNS_TOO:
        return None   # "have some water"
    to = words[i - 1] == "to"   # "get the kids to say hello"
    for k in range(i - 2 - to, max(-1, i - 5 - to), -1):
        if (words[k] in ("have", "make") and not to or words[k] == "get" and to) and all(
                w not in UNABLE_VERBS and w not in ACTION_VERBS and w not in _NOT_BEFORE - PERSONS - DETERMINERS
                for w in words[k + 1:i - to]):
            opened = _request_start(words, k, breaks)
            if opened == 0 or (opened - 1) in breaks or any(words[j] in JOINS for j in range(opened, k)):
                return k
    return None


def _part_end(words: list[str], i: int, doable: frozenset[str], breaks: frozenset[int]) -> int:
    """Where a part that goes on at ``i`` ends: at the "and" / "then" (or the typed comma) before a clause of a verb
    of ``doable`` or of the list, or before a run-on imperative of ``doable`` with its object ("bring it to me");
    else the sentence's end."""
    verbs = doable | UNABLE_VERBS
    for k in range(i, len(words)):
        nxt = _after_requests(words, k + 1) if words[k] in ("and", "then") else k if (k - 1) in breaks else None
        if nxt is not None and nxt < len(words) and (words[nxt] in verbs or _verb_at(words, nxt)[0]) and \
                (nxt + 1 >= len(words) or words[nxt + 1] not in _NOUN_AFTER):
            return k
        if k > i and words[k] in doable and words[k - 1] not in _NOT_BEFORE and words[k - 1] not in ("and", "then") \
                and k + 1 < len(words) and (words[k + 1] in DETERMINERS or words[k + 1] in PERSONS
                                            or words[k + 1] in ("it", "them")):
            return k
        if k > i and (k - 1) in breaks and _later_question(words, k):
            return k
    return len(words)


def _after_requests(words: list[str], i: int) -> int:
    """The first word from ``i`` that is no request ("then", "can you please"); a verb ("go") is one."""
    moved = True
    while moved:
        moved = False
        for request in _REQUESTS_BY_LENGTH:
            if request[0] not in ("go", "come") and tuple(words[i:i + len(request)]) == request:
                i, moved = i + len(request), True
                break
    return i


def _later_question(words: list[str], i: int) -> bool:
    return any(tuple(words[i:i + len(q)]) == q for q in LATER_QUESTIONS)


def _has_a_question(words: list[str], i: int) -> bool:
    """Someone else's question for the robot to answer ("tracy has a question"), not the speaker's ("i have one")."""
    asks = words[i:i + 2] in (["is", "asking"], ["are", "asking"])
    if not i or words[i - 1] in ("i", "we", "you") or not (asks or words[i] in ("has", "have")):
        return False
    k = i + 1 + (asks or words[i + 1:i + 2] == ["got"])
    k += k < len(words) and words[k] in PERSONS | {"you"}
    return words[k:k + 1] in (["a"], ["an"], ["some"]) and words[k + 1:k + 2] in (["question"], ["questions"])


def _question_start(words: list[str], breaks: frozenset[int]) -> tuple[int | None, int]:
    """The index a question about the world opens at (after "robot", "ok"; or a place said first: "on the bar,
    which item is the largest"), and that of its question word; (None, 0) when it is none."""
    i = 0
    while i < len(words) and words[i] in ("robot", "hey", "ok", "okay", "so", "now", "and", "then", "please"):
        i += 1
    if i < len(words) and words[i] in FRONT_PREPOSITIONS:
        for k in range(i + 1, min(i + 9, len(words))):
            if (k - 1) in breaks and _later_question(words, k) or words[k] in ("which", "how") and _later_question(
                    words, k) and not any(w in ACTION_VERBS or w in UNABLE_VERBS for w in words[i:k]):
                return i, k   # the place said first is part of the question
    if any(tuple(words[i:i + len(a)]) == a for a in ASKING):
        return i, i
    if i >= len(words) or words[i] not in QUESTION_OPENERS \
            or any(tuple(words[i:i + len(s)]) == s for s in SUGGESTIONS):
        return None, 0
    if words[i] in ("is", "are", "am") and (i + 1 >= len(words) or words[i + 1] in ("you", "we", "i")):
        return None, 0  # "are you ready", "is it": talk to the robot, for the methods' own gates
    if words[i] == "when" and i + 1 < len(words) and words[i + 1] not in AUXILIARIES:
        return None, 0  # "when you see her, give her the cup": a clause of time, not "when is dinner?"
    return i, i


def _rest(words: list[str], spans: list[tuple[int, int]]) -> list[str]:
    """The words left for a method: each part taken out with the requests and joins that opened it ("... and can you
    tell me"); a part that opens the sentence keeps its requests for the clause after it and loses the join
    ("can you tell me a joke and bring me a beer" -> "can you bring me a beer"). [] when only requests and joins
    are left: nothing to do."""
    keep = [True] * len(words)
    for start, end in spans:
        for k in range(start, end):
            keep[k] = False
        opened = _request_start(words, start)
        if opened > 0:
            for k in range(opened, start):
                keep[k] = False
        else:
            for k in range(opened, start):
                keep[k] = keep[k] and words[k] not in JOINS
            j = end
            while j < len(words) and words[j] in JOINS:
                keep[j], j = False, j + 1
    rest = [w for w, k in zip(words, keep) if k]
    return [] if _request_start(rest, len(rest)) == 0 else rest
