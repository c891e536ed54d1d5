"""Is the sentence asking for an action at all? Never act on "don't" (issue #20).

A command names an action and asks for it. Four kinds of sentence name an action and do not ask:
- ``prohibition``: "don't open the fridge", "stop following me", "no need to bring the towel";
- ``report``: "i already closed the window", "the kids are opening the fridge";
- ``question`` (about an action): "did you close the window", "who moved my keys";
- ``mention``: habits, abilities, words, wishes: "carrying boxes is hard work", "my friend 's robot
  can open doors", "the word bring has five letters", "i wish someone would cook".

``classify(words)`` reads the normalized words (robocmd.text.normalize: lower case, no punctuation, Penn clitics
split: "do n't", "let 's") and answers ``SpeechAct(kind, cue)``; kind "request" means: not one of the four, let
the method decide (greetings and questions to the robot go on to the methods, which have their own gates).
``CommandParser`` calls it on every method's input. The prohibition cues are in robocmd.text.prohibition.

The order of the tests is the design:
1. a prohibition anywhere wins, whatever else the sentence asks ("leave it, don't touch the glass"): a robot
   told not to act must not act;
2. a story or a word talked about ("in the video the robot brings a cup", "grab is a word");
3. a request cue keeps the sentence a command even beside a report or a need: "can / could / would you",
   "why do n't you", "you should", "i need you to", "please", "let 's", or an action verb in the imperative
   where a clause opens ("i 'm hungry go to the kitchen");
4. a description of the surroundings ("there are ...", "this is ...", "you are in ...") is a HuRIC command
   (Being_located, Being_in_category): passed on;
5. then a question, a report, a mention, each from the shape of its verb (robocmd.text.clause_shape): an auxiliary
   first ("did you ..."), a subject with a past tense, a perfect or a progressive ("i closed", "he has taken",
   "mom is cooking"), a habit, an ability, an infinitive or a gerund subject.
The cues are linguistic (verb forms, closed word classes), so that commands stay commands: every HuRIC train
and dev command is a "request" here (scripts/check_speech_acts.py, last in 5bf66b6, printed the figures).

Example:
    >>> classify("do n't open the fridge".split())
    SpeechAct(kind='prohibition', cue="do n't")
    >>> classify("stop the tap".split()).kind, classify("who moved my keys".split()).kind
    ('request', 'question')
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.text.clause_shape import (
    CLOSED, OBJECT_START, at, before_adverbs, chain_start, clause_start, clear_subject, expand, is_gerund, opening,
    plural_noun, span, subject_kind, verbish,
)
from robocmd.text.prohibition import prohibition
from robocmd.text.unable import UNABLE_VERBS
from robocmd.text.verb_forms import ACTION_VERBS, AMBIGUOUS_PAST, ING, PAST_ONLY, THIRD_PERSON
from robocmd.text.word_classes import (
    AUXILIARIES, BE, CLAUSE_WORDS, COORDINATORS, DETERMINERS, FAMILY, FILLERS, HABIT_ADVERBS, HAVE, MODALS, NEGATIONS,
    OBJECT_PRONOUNS, PREPOSITIONS, SAYING, SUBJECT_PRONOUNS, TIME_CUES, WH_WORDS,
)

KINDS = ("request", "prohibition", "report", "question", "mention")


@dataclass(frozen=True)
class SpeechAct:
    kind: str
    cue: str = ""   # the words that decided it ("" for a request with no cue)


# Verbs that take a bare infinitive after their object: "let us put", "saw the cat go".
_CAUSATIVE = frozenset("let lets make makes made help helps helped see saw sees watch watched hear heard".split())
# Stories, shows and games: what happens in them is told, not asked ("in the video the robot brings a cup").
_FRAME_NOUNS = frozenset("video videos film movie movies book story dream dreams game games chess ad advert "
                         "advertisement commercial tutorial show tv news cartoon series novel picture photo song "
                         "documentary play".split())
# Words about words: "grab is an informal word", "the verb take has many meanings".
_WORD_TALK = frozenset("word words verb verbs noun nouns adjective adjectives meaning meanings means synonym "
                       "synonyms tense spelling spelled spelt pronounced pronounce letters syllables".split())
# What follows a verb that is itself the subject: "grab IS a word", "take HAS an irregular past".
_AFTER_VERB_AS_WORD = frozenset("is was has means meant".split())
# Verbs after which an infinitive is a need or a plan, for the method to read ("i need to go").
_NEED_BEFORE_TO = frozenset("want wants wanted wanna need needs needed have has had got gotta ought going "
                            "'ve".split())
_WOULD = frozenset({"would", "'d"})
_LIKING = frozenset("like likes liked love loves loved hate hates hated enjoy enjoys enjoyed prefer prefers".split())
# Verbs of requests that are not actions on things ("tell me what you cooked", "show me the way").
# A verb of an action no frame holds asks for it too ("answer her question after you have found her"): the parser
# then says it cannot (robocmd.text.unable).
_REQUEST_VERBS = ACTION_VERBS | UNABLE_VERBS | frozenset("tell show remind wake call ask bring".split())
# Action verbs that are adjectives too: after a noun they describe it ("the window open").
_ADJECTIVE_VERBS = frozenset("open close clean dry empty".split())
_NICE = frozenset("nice great good lovely cool helpful wonderful fantastic better perfect".split())


# --- 2. stories and words ------------------------------------------------------------------------

def story_or_word(w: list[str]) -> str | None:
    """A story frame at the start, or words talked about as words.

    Example: story_or_word("in the video the robot brings a cup".split()) == "in the video";
             story_or_word("grab is an informal word".split()) == "grab is"
    """
    first = opening(w)
    a, b, c = at(w, first), at(w, first + 1), at(w, first + 2)
    if a in ("in", "on") and (b in _FRAME_NOUNS or (b in DETERMINERS and c in _FRAME_NOUNS)):
        return span(w, first, 2 if b in _FRAME_NOUNS else 3)
    if a in ACTION_VERBS and b in _AFTER_VERB_AS_WORD:
        return span(w, first, 2)
    if a == "to" and b in ACTION_VERBS and c in ("means", "is"):
        return span(w, first, 3)
    for k, word in enumerate(w):
        if word in _WORD_TALK:
            return word
        if word in ("say", "says", "said") and at(w, k + 1) in ACTION_VERBS and at(w, k + 2) not in OBJECT_START:
            return span(w, k, 2)  # "my brother says bring instead of take"
    return None


# --- 3. requests -------------------------------------------------------------------------------

def _imperative(w: list[str], j: int, first: int, doubts: bool, asked: bool) -> bool:
    """Whether the action verb at ``j`` opens an imperative clause.

    ``doubts``: the sentence already holds a question opener or a report before ``j``, so that an
    action verb after "and" / "then" is most likely the same subject's ("did you open the window
    and close the door"); ``asked``: the sentence opens as a question, which a run-on clause
    without "and" does not leave either ("did you see the cat go out"). After a report a run-on
    clause is a command: "i dropped my fork bring me a new one".
    """
    if w[j] not in _REQUEST_VERBS or at(w, j + 1) in _AFTER_VERB_AS_WORD or at(w, j + 1) in MODALS:
        return False
    if j == first:
        return True
    before = w[j - 1]
    if j == first + 1 and subject_kind(w, first) == "name":
        return True  # "michael carry me the phone", "tom put the keys ..."
    if (before in CLAUSE_WORDS or before in FILLERS) and at(w, j - 2) not in DETERMINERS:
        return not (doubts and before in COORDINATORS)  # ("did THE ROBOT clean": a noun, not an address)
    # a run-on clause ("i 'm hungry go to the kitchen"): after an open-class word, an object follows
    if asked or before in CLOSED or before in SUBJECT_PRONOUNS or before in OBJECT_PRONOUNS or before == "you" \
            or plural_noun(before) or before in FAMILY or before in THIRD_PERSON:
        return False
    if any(w[k] in _CAUSATIVE for k in range(max(0, j - 3), j)):
        return False  # "let us put", "saw the cat go"
    if w[j] in _ADJECTIVE_VERBS and at(w, j + 1) not in DETERMINERS | OBJECT_PRONOUNS:
        return False  # "leave the window open by mistake": an adjective; "a mess clean it up": a verb
    if not any(verbish(x) for x in w[first:j]):
        return False  # only a noun phrase before: its subject ("the robot put my book on the shelf")
    return at(w, j + 1) in OBJECT_START or j + 1 == len(w)


def request(w: list[str], doubt_from: int | None = None, asked: bool = False) -> str | None:
    """The cue that asks for an action, or None.

    ``doubt_from``: the index of a question opener or report found earlier, ``asked``: whether the
    sentence opens as a question (see ``_imperative``).
    Example: request("i 'm hungry go to the kitchen".split()) == "go";
             request("can you bring it".split()) == "can you"; request("i closed the door".split()) is None
    """
    first = opening(w)
    for k, word in enumerate(w):
        nxt = at(w, k + 1)
        if word in ("can", "could", "would", "will", "may", "might", "wo", "ca", "shall") and nxt == "you":
            return span(w, k, 2)
        if word == "why" and span(w, k + 1, 3) == "do n't you":
            return "why do n't you"
        if word == "why" and nxt == "not":
            return "why not"
        if word == "you" and (nxt in ("should", "must") or span(w, k + 1, 2) in ("need to", "have to", "'d better")):
            return span(w, k, 2)
        if word in ("need", "want", "like", "love") and nxt == "you" and at(w, k + 2) in ("to", "in", "here"):
            return span(w, k, 3)  # "i need you to bring ...", "i 'd like you to", "i need you in the bathroom"
        if word == "please":
            return "please"
        if word in ("forget", "remember") and nxt == "to" and (at(w, k - 1) in NEGATIONS or clause_start(w, k, first)):
            return span(w, k - 1, 3) if at(w, k - 1) in NEGATIONS else span(w, k, 2)  # "do n't forget to close it"
        if word == "let" and nxt in ("'s", "us", "me"):
            return span(w, k, 2)
        if word == "if" and nxt == "you" and at(w, k - 1) in _NICE:
            return span(w, k - 1, 3)  # "it would be great if you brought ..."
    for j in range(len(w)):
        if _imperative(w, j, first, doubt_from is not None and doubt_from < j, asked):
            return w[j]
    return None


# --- 4. the surroundings -----------------------------------------------------------------------

def scene(w: list[str]) -> str | None:
    """A description of where things are, opening the sentence (a HuRIC command).

    Example: scene("this is a bed room where we can find a bed".split()) == "this is"
    """
    first = opening(w)
    a, b = at(w, first), at(w, first + 1)
    if (a == "there" and b in ("is", "are", "'s", "was", "were")) or (a in ("this", "here") and b in ("is", "'s")) \
            or (a == "these" and b == "are") or (a == "you" and b in ("are", "'re") and at(w, first + 2) in PREPOSITIONS) \
            or (a == "in" and b == "this"):
        return span(w, first, 2)
    return None


# --- 5. questions, reports, mentions -----------------------------------------------------------

def question(w: list[str]) -> str | None:
    """A question about an action: an auxiliary of the past first, or a wh-word before one.

    Example: question("did you close the window".split()) == "did";
             question("why do n't you go around".split()) is None
    """
    first = opening(w)
    a, b = at(w, first), at(w, first + 1)
    if a in ("did", "have", "has", "had", "was", "were"):
        after = at(w, first + 2) if b in NEGATIONS else b
        if after and after not in ("a", "an", "some", "any", "to", "no"):
            return span(w, first, 2 if b in NEGATIONS else 1)
    if a in ("is", "are", "am") and any(is_gerund(x) for x in w[first + 2:first + 5]):
        return a  # "are you following me"
    if a in WH_WORDS:
        if span(w, first + 1, 3) == "do n't you" or b in ("not", "about"):
            return None
        if b in PAST_ONLY or b in AMBIGUOUS_PAST:
            return span(w, first, 2)  # "who moved my keys", "who put the towel on the bed"
        for k in range(first + 1, min(first + 5, len(w))):
            if w[k] in ("did", "have", "has", "had", "was", "were") or (w[k] == "'s" and at(w, k + 1) == "been"):
                return span(w, first, k - first + 1) if k - first < 3 else f"{a} ... {w[k]}"
            if w[k] in ("is", "are") and any(x in ING for x in w[k + 1:k + 4]):
                return f"{a} ... {w[k]}"
    return None


def report(w: list[str]) -> tuple[str, int] | None:
    """(cue, index) of a subject with a past tense, a perfect, a progressive or "used to".

    Example: report("i already closed the window".split()) == ("i already closed", 0);
             report("robot put this plate in the center".split()) is None (an address, not a subject)
    """
    time_cue = any(x in TIME_CUES for x in w) or "this morning" in " ".join(w)
    for j, word in enumerate(w):
        k = before_adverbs(w, j)
        subject = subject_kind(w, k)
        before = at(w, k)
        cue = span(w, k, j - k + 1) if k >= 0 else word
        if word in PAST_ONLY:
            if before in ("was", "were") or before in HAVE or (before == "'s" and at(w, k - 1) != "let"):
                return cue, k  # a past passive or a perfect: "the cups were cleaned", "he 's taken"
            if subject is not None:
                return cue, k
        elif word in AMBIGUOUS_PAST:
            if before in HAVE:
                return cue, k
            follows = at(w, j + 1) in OBJECT_START
            if follows and (clear_subject(w, k) or (subject in ("you", "name") and time_cue)):
                return cue, k
        if word in ING and (before in BE - {"being"}) and not (before == "'s" and at(w, k - 1) == "let"):
            s = chain_start(w, k)
            if subject_kind(w, s) is not None:
                return span(w, s, j - s + 1), s  # "mom is cooking", "the kids have been leaving"
        if word in ING and before in ("keep", "keeps", "kept") and subject_kind(w, k - 1) is not None:
            return span(w, k - 1, j - k + 2), k - 1  # "my brother keeps taking my charger"
        if word == "used" and at(w, j + 1) == "to" and subject is not None:
            return span(w, k, j - k + 2), k
        if word in ACTION_VERBS and before in NEGATIONS and at(w, k - 1) == "did" and subject_kind(w, k - 2) is not None:
            return span(w, k - 2, j - k + 3), k - 2  # "anna did n't close the window"
    return None


def mention(w: list[str]) -> str | None:
    """An action as a habit, an ability, a liking, a wish, a rule told, an infinitive or a gerund subject.

    Example: mention("carrying boxes upstairs is hard work".split()) == "carrying";
             mention("my friend 's robot can open doors".split()) == "robot can open"
    """
    first = opening(w)
    if first < len(w) and is_gerund(w[first]):
        return w[first]  # a gerund subject: "carrying boxes upstairs is hard work"
    for j, word in enumerate(w):
        k = before_adverbs(w, j)
        before = at(w, k)
        nxt = at(w, j + 1)
        if word == "wish" and subject_kind(w, k) is not None:
            return span(w, k, j - k + 1)
        if word in _LIKING and (at(w, j - 1) not in _WOULD) and subject_kind(w, k) is not None and (
                (nxt == "to" and at(w, j + 2) in ACTION_VERBS) or is_gerund(nxt)):
            return span(w, k, j - k + 2)  # "my dog loves to fetch sticks", "she loves moving furniture"
        if word == "if" and before in _NICE and nxt != "you":
            return span(w, k, 2)  # "it would be nice if the dishes cleaned themselves"
        if word in SAYING and at(w, j + 1 + (nxt in OBJECT_PRONOUNS - {"you"} or nxt == "people")) in ("to", "how"):
            return span(w, j, 3)  # "the recipe says to put ...", "the doctor told me to take a walk"
        if word in ACTION_VERBS and before in MODALS | {"can", "cannot"} | NEGATIONS:
            m = k if before not in NEGATIONS else k - 1
            modal_subject = subject_kind(w, before_adverbs(w, m))
            negated = before in NEGATIONS
            who = at(w, before_adverbs(w, m))
            if at(w, m) in MODALS and modal_subject is not None and modal_subject != "you" \
                    and not (negated and who in ("i", "we")) and modal_subject != "name":
                return span(w, before_adverbs(w, m), j - before_adverbs(w, m) + 1)  # "my friend 's robot can open"
        if word in HABIT_ADVERBS and clear_subject(w, j - 1):
            return span(w, j - 1, 2)  # "he always forgets to turn off the lights"
        if word in THIRD_PERSON and (subject_kind(w, j - 1) == "relative" or (
                subject_kind(w, j - 1) in ("pronoun", "np", "family") and nxt not in AUXILIARIES)):
            return span(w, j - 1, 2)  # "the hotel robot brings towels", "a robot that cooks"
        plural_subject = subject_kind(w, j - 1) == "relative" or at(w, j - 1) in ("they", "we", "people") or (
            subject_kind(w, j - 1) in ("np", "plural") and plural_noun(w[j - 1]))
        if word in ACTION_VERBS and plural_subject and nxt not in AUXILIARIES:
            return span(w, j - 1, 2)  # "robots that move chairs", "in my country we take our shoes off"
        if word == "to" and nxt in ACTION_VERBS and before not in _NEED_BEFORE_TO and before != "you" \
                and not (before in _LIKING and at(w, k - 1) in _WOULD) and not (
                    before == "like" and at(w, k - 1) in ("would", "'d")):
            return span(w, j, 2)  # "learning to cook", "it must be hard to carry a fridge"
        if word in ING and before in ("of", "at", "about", "for") and k >= 0:
            return span(w, k, 2)  # "i 'm scared of leaving the gas on"
        if is_gerund(word) and nxt in ("is", "was", "saves", "makes", "takes", "can") and j > first:
            return span(w, j, 2)  # "i think cooking is a form of art"
    return None


# --- the whole test ----------------------------------------------------------------------------

def classify(words) -> SpeechAct:
    """The speech act of normalized words (module docstring: the order of the tests).

    Example: classify("i already closed the window".split()) == SpeechAct("report", "i already closed")
    """
    w = expand([str(x) for x in words])
    cue = prohibition(w)
    if cue:
        return SpeechAct("prohibition", cue)
    cue = story_or_word(w)
    if cue:
        return SpeechAct("mention", cue)
    asked = question(w)
    told = report(w)
    doubt_from = opening(w) if asked else (told[1] if told else None)
    cue = request(w, doubt_from, asked is not None)
    if cue:
        return SpeechAct("request", cue)
    cue = scene(w)
    if cue:
        return SpeechAct("request", cue)
    if asked:
        return SpeechAct("question", asked)
    if told:
        return SpeechAct("report", told[0])
    cue = mention(w)
    if cue:
        return SpeechAct("mention", cue)
    return SpeechAct("request", "")


def explanation(act: SpeechAct) -> str:
    """The error text of the parser's attempt for a sentence that is not a request."""
    why = {"prohibition": "the robot is told not to act", "report": "an action is reported, not asked for",
           "question": "a question about an action, not a request", "mention": "an action is talked about, not asked for"}
    return f"{act.kind}: '{act.cue}' \u2014 {why[act.kind]}"
