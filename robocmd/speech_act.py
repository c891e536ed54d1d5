"""Is the sentence asking for an action at all? Never act on "don't" (issue #20).

A command names an action and asks for it. Four kinds of sentence name an action and do not ask:

- ``prohibition``: "don't open the fridge", "stop following me", "no need to bring the towel";
- ``report``: "i already closed the window", "the kids are opening the fridge";
- ``question`` (about an action): "did you close the window", "who moved my keys";
- ``mention``: habits, abilities, words, wishes: "carrying boxes is hard work", "my friend 's robot
  can open doors", "the word bring has five letters", "i wish someone would cook".

``classify(words)`` reads the normalized words (robocmd.normalize: lower case, no punctuation,
Penn clitics split: "do n't", "let 's") and answers ``SpeechAct(kind, cue)``; kind "request"
means: not one of the four, let the method decide (greetings and questions to the robot go on to
the methods, which have their own gates). ``CommandParser`` calls it on every method's input.

The order of the tests is the design:
1. a prohibition anywhere wins, whatever else the sentence asks ("leave it, don't touch the
   glass"): a robot told not to act must not act;
2. a story or a word talked about ("in the video the robot brings a cup", "grab is a word");
3. a request cue keeps the sentence a command even beside a report or a need: "can / could /
   would you", "why do n't you", "you should", "i need you to", "please", "let 's", or an action
   verb in the imperative where a clause opens ("i 'm hungry go to the kitchen");
4. a description of the surroundings ("there are ...", "this is ...", "you are in ...") is a
   HuRIC command (Being_located, Being_in_category): passed on;
5. then a question, a report, a mention, each from the shape of its verb: an auxiliary first
   ("did you ..."), a subject with a past tense, a perfect or a progressive ("i closed", "he has
   taken", "mom is cooking"), a habit, an ability, an infinitive or a gerund subject.
The cues are linguistic (verb forms from robocmd.verb_forms, closed word classes), so that
commands stay commands: every HuRIC train and dev command is a "request" here
(scripts/check_speech_acts.py prints the figures).

Example:
    >>> classify("do n't open the fridge".split())
    SpeechAct(kind='prohibition', cue="do n't")
    >>> classify("stop the tap".split()).kind, classify("robot why do n't you go around".split()).kind
    ('request', 'request')
    >>> classify("who moved my keys".split()).kind
    'question'
"""

from __future__ import annotations

from dataclasses import dataclass

from robocmd.verb_forms import ACTION_VERBS, AMBIGUOUS_PAST, ING, PARTICIPLE, PAST_ONLY, THIRD_PERSON
from robocmd.word_classes import (
    PREPOSITIONS, PARTICLES, JOINED, FILLERS, FILLER_PAIRS, CLAUSE_WORDS, COORDINATORS, SUBJECT_PRONOUNS,
    OBJECT_PRONOUNS, RELATIVES, FAMILY, DETERMINERS, NEGATIONS, MODALS, BE, HAVE, AUXILIARIES, ADVERBS,
    HABIT_ADVERBS, TIME_CUES, WH_WORDS,
)

KINDS = ("request", "prohibition", "report", "question", "mention")


@dataclass(frozen=True)
class SpeechAct:
    kind: str
    cue: str = ""   # the words that decided it ("" for a request with no cue)


# Words a verb's object or complement starts with: "bring ME", "go TO", "turn ON", "grab THE".
_OBJECT_START = DETERMINERS | OBJECT_PRONOUNS | PREPOSITIONS | PARTICLES | frozenset(
    "this that these those everything something anything one".split())
# Closed-class words: never a subject noun, a name or a clause of their own.
_CLOSED = (DETERMINERS | PREPOSITIONS | AUXILIARIES | NEGATIONS | RELATIVES | WH_WORDS | ADVERBS
           | frozenset("to and or but if when while because as than so not".split()))
# Verbs that take a bare infinitive after their object: "let us put", "saw the cat go".
_CAUSATIVE = frozenset("let lets make makes made help helps helped see saw sees watch watched hear heard".split())
# -ing words that are nouns, not gerunds.
_NOT_GERUNDS = frozenset("thing something anything everything nothing morning evening ceiling ring king string "
                         "building wing sibling pudding clothing bedding railing painting spring swing".split())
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
_SAYING = frozenset("say says said tell tells told ask asks asked remind reminds reminded teach teaches taught "
                    "warn warns warned".split())
# Verbs of requests that are not actions on things ("tell me what you cooked", "show me the way").
_REQUEST_VERBS = ACTION_VERBS | frozenset("tell show remind wake call ask bring".split())
# Action verbs that are adjectives too: after a noun they describe it ("the window open").
_ADJECTIVE_VERBS = frozenset("open close clean dry empty".split())
_NICE = frozenset("nice great good lovely cool helpful wonderful fantastic better perfect".split())


def _expand(words) -> list[str]:
    out: list[str] = []
    for i, word in enumerate(words):
        if word == "lets" and i == 0:
            out += ["let", "'s"]  # "lets go" typed at the start; "lets" after a subject is the verb
        else:
            out += JOINED.get(word, word).split()
    return out


def _opening(w: list[str], i: int = 0) -> int:
    """The index of the first word after the fillers from ``i``: "hey robot, no, do n't ..." -> "do"."""
    while i < len(w):
        if i + 1 < len(w) and (w[i], w[i + 1]) in FILLER_PAIRS:
            i += 2
        elif w[i] in FILLERS:
            i += 1
        else:
            break
    return i


def _at(w: list[str], i: int) -> str:
    return w[i] if 0 <= i < len(w) else ""


def _before_adverbs(w: list[str], j: int) -> int:
    """The index of the word before ``j``, skipping adverbs ("i ALREADY closed" -> "i")."""
    k = j - 1
    while k >= 0 and w[k] in ADVERBS:
        k -= 1
    return k


def _chain_start(w: list[str], k: int) -> int:
    """The index of the subject before the auxiliaries ending at ``k``: "the kids HAVE BEEN leaving" -> "kids"."""
    while k >= 0 and (w[k] in AUXILIARIES or w[k] in ADVERBS):
        k -= 1
    return k


def _is_gerund(word: str) -> bool:
    return word in ING or (word.endswith("ing") and len(word) > 5 and word not in _NOT_GERUNDS)


def _verbish(word: str) -> bool:
    """A word that makes a clause: a verb form or a subject pronoun ("i 'm hungry", "i want some fruit")."""
    return (word in AUXILIARIES or word in ACTION_VERBS or word in PAST_ONLY or word in ING or word in THIRD_PERSON
            or word in SUBJECT_PRONOUNS or word == "you")


def _plural_noun(word: str) -> bool:
    return (len(word) > 3 and word.endswith("s") and not word.endswith(("ss", "us", "is", "'s"))
            and word not in _CLOSED and word not in THIRD_PERSON)


def _subject(w: list[str], k: int) -> str | None:
    """What the word at ``k`` is as the subject of the verb after it.

    "pronoun" (i, he, someone), "you", "relative" (who, that), "family" (mom), "np" (a noun after
    a determiner or a possessive: "my sister", "the man from the shop"), "plural" (robots), "name"
    (a bare open-class word: a name or an address, "tom", "robot"), or None (no subject: a
    determiner, a preposition, a verb, nothing).
    """
    if k < 0:
        return None
    word = w[k]
    if word in SUBJECT_PRONOUNS:
        return "pronoun"
    if word == "you":
        return "you"
    if word in RELATIVES:
        return "relative"
    if word in FAMILY:
        return "family"
    if word in _CLOSED or word in OBJECT_PRONOUNS or word in PARTICLES:
        return None
    for back in range(k - 1, max(k - 4, -1), -1):  # "my SISTER", "the hotel ROBOT", "my robot VACUUM"
        if w[back] in DETERMINERS or w[back] == "'s":
            return "np"
        if w[back] in _CLOSED or w[back] in ACTION_VERBS:
            break
    if word in ACTION_VERBS or word in PAST_ONLY or word in ING or word in THIRD_PERSON or word in FILLERS:
        return None  # a verb, or a bare "robot" / "please": an address, not a subject
    if _plural_noun(word):
        return "plural"
    return "name"


def _clear_subject(w: list[str], k: int) -> bool:
    """A subject that cannot be an address: not "you", not a bare name ("robot put ..." is a command)."""
    return _subject(w, k) in ("pronoun", "relative", "family", "np", "plural")


def _words(w: list[str], i: int, n: int) -> str:
    return " ".join(w[i:i + n])


# --- 1. prohibitions ---------------------------------------------------------------------------

def _clause_start(w: list[str], k: int, first: int) -> bool:
    """Whether a clause may open at ``k``: the sentence's first word or right after a clause or filler word."""
    return k == first or (k > 0 and (w[k - 1] in CLAUSE_WORDS or w[k - 1] in FILLERS))


def prohibition(w: list[str]) -> str | None:
    """The cue of a prohibition anywhere in the sentence, or None.

    Example: prohibition("no no leave it do n't touch the glass".split()) == "do n't";
             prohibition("stop the tap".split()) is None ("stop" + a noun is HuRIC's command)
    """
    first = _opening(w)
    for k, word in enumerate(w):
        nxt, nxt2 = _at(w, k + 1), _at(w, k + 2)
        if word == "do" and nxt in NEGATIONS:
            before = _at(w, k - 1)
            if before == "why":
                continue  # "why do n't you go around": HuRIC 3123, a request
            if nxt2 == "you" and _at(w, k + 3) in ("think", "know", "want", "like", "remember", "see", "mind"):
                continue  # "do n't you think ..."
            if nxt2 == "forget" or (nxt2 in ("hesitate", "fail") and _at(w, k + 3) == "to"):
                continue  # "do n't forget to close the window", "do n't forget the pen" ask for the action
            if (before in SUBJECT_PRONOUNS and before != "it") or before in ("you", "if") or before in RELATIVES:
                # ("leave it , do n't touch the glass": "it" ends the clause before)
                # "i do n't know" is not a prohibition; "you do n't need to check" and "we do n't need you to" are
                if nxt2 in ("need", "have") and before in ("you", "we"):
                    return _words(w, k - 1, 5 if _at(w, k + 3) in ("to", "you") else 4)
                continue
            return _words(w, k, 2)
        if word == "never" and _clause_start(w, k, first) and nxt not in ("mind", "forget"):
            return "never"
        if word in ("must", "should", "may", "can", "ca", "shall") and nxt in NEGATIONS and \
                (_at(w, k - 1) == "you" or (word in ("must", "should") and _clause_start(w, k, first))):
            return _words(w, k - 1 if _at(w, k - 1) == "you" else k, 3 if _at(w, k - 1) == "you" else 2)
        if word == "not" and nxt == "allowed" and nxt2 == "to":
            return "not allowed to"
        if word == "not" and nxt == "to" and (_at(w, k - 1) in _SAYING or _at(w, k - 2) in _SAYING
                                              or _at(w, k - 1) == "try"):
            return _words(w, k - 2 if _at(w, k - 2) in _SAYING else k - 1, 4 if _at(w, k - 2) in _SAYING else 3)
        if word == "no" and nxt in ("need", "more") and (nxt == "need" or _is_gerund(nxt2)):
            return _words(w, k, 2)
        if word == "under" and nxt == "no" and nxt2 == "circumstances":
            return "under no circumstances"
        if word == "let" and nxt in ("'s", "us") and nxt2 == "not":
            return _words(w, k, 3)
        if word in ("stop", "quit", "avoid") and _is_gerund(nxt) and _clause_start(w, k, first):
            return _words(w, k, 2)
        if word == "not" and nxt in _OBJECT_START and nxt != "now" and (k == first or _at(w, k - 1) == "no"):
            return _words(w, k, 2)  # "no , not the red mug": a correction that calls the action off
    return None


# --- 2. stories and words ------------------------------------------------------------------------

def story_or_word(w: list[str]) -> str | None:
    """A story frame at the start, or words talked about as words.

    Example: story_or_word("in the video the robot brings a cup".split()) == "in the video";
             story_or_word("grab is an informal word".split()) == "grab is"
    """
    first = _opening(w)
    a, b, c = _at(w, first), _at(w, first + 1), _at(w, first + 2)
    if a in ("in", "on") and (b in _FRAME_NOUNS or (b in DETERMINERS and c in _FRAME_NOUNS)):
        return _words(w, first, 2 if b in _FRAME_NOUNS else 3)
    if a in ACTION_VERBS and b in _AFTER_VERB_AS_WORD:
        return _words(w, first, 2)
    if a == "to" and b in ACTION_VERBS and c in ("means", "is"):
        return _words(w, first, 3)
    for k, word in enumerate(w):
        if word in _WORD_TALK:
            return word
        if word in ("say", "says", "said") and _at(w, k + 1) in ACTION_VERBS and _at(w, k + 2) not in _OBJECT_START:
            return _words(w, k, 2)  # "my brother says bring instead of take"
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
    if w[j] not in _REQUEST_VERBS or _at(w, j + 1) in _AFTER_VERB_AS_WORD or _at(w, j + 1) in MODALS:
        return False
    if j == first:
        return True
    before = w[j - 1]
    if j == first + 1 and _subject(w, first) == "name":
        return True  # "michael carry me the phone", "tom put the keys ..."
    if (before in CLAUSE_WORDS or before in FILLERS) and _at(w, j - 2) not in DETERMINERS:
        return not (doubts and before in COORDINATORS)  # ("did THE ROBOT clean": a noun, not an address)
    # a run-on clause ("i 'm hungry go to the kitchen"): after an open-class word, an object follows
    if asked or before in _CLOSED or before in SUBJECT_PRONOUNS or before in OBJECT_PRONOUNS or before == "you" \
            or _plural_noun(before) or before in FAMILY or before in THIRD_PERSON:
        return False
    if any(w[k] in _CAUSATIVE for k in range(max(0, j - 3), j)):
        return False  # "let us put", "saw the cat go"
    if w[j] in _ADJECTIVE_VERBS and _at(w, j + 1) not in DETERMINERS | OBJECT_PRONOUNS:
        return False  # "leave the window open by mistake": an adjective; "a mess clean it up": a verb
    if not any(_verbish(x) for x in w[first:j]):
        return False  # only a noun phrase before: its subject ("the robot put my book on the shelf")
    return _at(w, j + 1) in _OBJECT_START or j + 1 == len(w)


def request(w: list[str], doubt_from: int | None = None, asked: bool = False) -> str | None:
    """The cue that asks for an action, or None.

    ``doubt_from``: the index of a question opener or report found earlier, ``asked``: whether the
    sentence opens as a question (see ``_imperative``).
    Example: request("i 'm hungry go to the kitchen".split()) == "go";
             request("can you bring it".split()) == "can you"; request("i closed the door".split()) is None
    """
    first = _opening(w)
    for k, word in enumerate(w):
        nxt = _at(w, k + 1)
        if word in ("can", "could", "would", "will", "may", "might", "wo", "ca", "shall") and nxt == "you":
            return _words(w, k, 2)
        if word == "why" and _words(w, k + 1, 3) == "do n't you":
            return "why do n't you"
        if word == "why" and nxt == "not":
            return "why not"
        if word == "you" and (nxt in ("should", "must") or _words(w, k + 1, 2) in ("need to", "have to", "'d better")):
            return _words(w, k, 2)
        if word in ("need", "want", "like", "love") and nxt == "you" and _at(w, k + 2) in ("to", "in", "here"):
            return _words(w, k, 3)  # "i need you to bring ...", "i 'd like you to", "i need you in the bathroom"
        if word == "please":
            return "please"
        if word in ("forget", "remember") and nxt == "to" and (_at(w, k - 1) in NEGATIONS or _clause_start(w, k, first)):
            return _words(w, k - 1, 3) if _at(w, k - 1) in NEGATIONS else _words(w, k, 2)  # "do n't forget to close it"
        if word == "let" and nxt in ("'s", "us", "me"):
            return _words(w, k, 2)
        if word == "if" and nxt == "you" and _at(w, k - 1) in _NICE:
            return _words(w, k - 1, 3)  # "it would be great if you brought ..."
    for j in range(len(w)):
        if _imperative(w, j, first, doubt_from is not None and doubt_from < j, asked):
            return w[j]
    return None


# --- 4. the surroundings -----------------------------------------------------------------------

def scene(w: list[str]) -> str | None:
    """A description of where things are, opening the sentence (a HuRIC command).

    Example: scene("this is a bed room where we can find a bed".split()) == "this is"
    """
    first = _opening(w)
    a, b = _at(w, first), _at(w, first + 1)
    if (a == "there" and b in ("is", "are", "'s", "was", "were")) or (a in ("this", "here") and b in ("is", "'s")) \
            or (a == "these" and b == "are") or (a == "you" and b in ("are", "'re") and _at(w, first + 2) in PREPOSITIONS) \
            or (a == "in" and b == "this"):
        return _words(w, first, 2)
    return None


# --- 5. questions, reports, mentions -----------------------------------------------------------

def question(w: list[str]) -> str | None:
    """A question about an action: an auxiliary of the past first, or a wh-word before one.

    Example: question("did you close the window".split()) == "did";
             question("why do n't you go around".split()) is None
    """
    first = _opening(w)
    a, b = _at(w, first), _at(w, first + 1)
    if a in ("did", "have", "has", "had", "was", "were"):
        after = _at(w, first + 2) if b in NEGATIONS else b
        if after and after not in ("a", "an", "some", "any", "to", "no"):
            return _words(w, first, 2 if b in NEGATIONS else 1)
    if a in ("is", "are", "am") and any(_is_gerund(x) for x in w[first + 2:first + 5]):
        return a  # "are you following me"
    if a in WH_WORDS:
        if _words(w, first + 1, 3) == "do n't you" or b in ("not", "about"):
            return None
        if b in PAST_ONLY or b in AMBIGUOUS_PAST:
            return _words(w, first, 2)  # "who moved my keys", "who put the towel on the bed"
        for k in range(first + 1, min(first + 5, len(w))):
            if w[k] in ("did", "have", "has", "had", "was", "were") or (w[k] == "'s" and _at(w, k + 1) == "been"):
                return _words(w, first, k - first + 1) if k - first < 3 else f"{a} ... {w[k]}"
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
        k = _before_adverbs(w, j)
        subject = _subject(w, k)
        before = _at(w, k)
        cue = _words(w, k, j - k + 1) if k >= 0 else word
        if word in PAST_ONLY:
            if before in ("was", "were") or before in HAVE or (before == "'s" and _at(w, k - 1) != "let"):
                return cue, k  # a past passive or a perfect: "the cups were cleaned", "he 's taken"
            if subject is not None:
                return cue, k
        elif word in AMBIGUOUS_PAST:
            if before in HAVE:
                return cue, k
            follows = _at(w, j + 1) in _OBJECT_START
            if follows and (_clear_subject(w, k) or (subject in ("you", "name") and time_cue)):
                return cue, k
        if word in ING and (before in BE - {"being"}) and not (before == "'s" and _at(w, k - 1) == "let"):
            s = _chain_start(w, k)
            if _subject(w, s) is not None:
                return _words(w, s, j - s + 1), s  # "mom is cooking", "the kids have been leaving"
        if word in ING and before in ("keep", "keeps", "kept") and _subject(w, k - 1) is not None:
            return _words(w, k - 1, j - k + 2), k - 1  # "my brother keeps taking my charger"
        if word == "used" and _at(w, j + 1) == "to" and subject is not None:
            return _words(w, k, j - k + 2), k
        if word in ACTION_VERBS and before in NEGATIONS and _at(w, k - 1) == "did" and _subject(w, k - 2) is not None:
            return _words(w, k - 2, j - k + 3), k - 2  # "anna did n't close the window"
    return None


def mention(w: list[str]) -> str | None:
    """An action as a habit, an ability, a liking, a wish, a rule told, an infinitive or a gerund subject.

    Example: mention("carrying boxes upstairs is hard work".split()) == "carrying";
             mention("my friend 's robot can open doors".split()) == "robot can open"
    """
    first = _opening(w)
    if first < len(w) and _is_gerund(w[first]):
        return w[first]  # a gerund subject: "carrying boxes upstairs is hard work"
    for j, word in enumerate(w):
        k = _before_adverbs(w, j)
        before = _at(w, k)
        nxt = _at(w, j + 1)
        if word == "wish" and _subject(w, k) is not None:
            return _words(w, k, j - k + 1)
        if word in _LIKING and (_at(w, j - 1) not in _WOULD) and _subject(w, k) is not None and (
                (nxt == "to" and _at(w, j + 2) in ACTION_VERBS) or _is_gerund(nxt)):
            return _words(w, k, j - k + 2)  # "my dog loves to fetch sticks", "she loves moving furniture"
        if word == "if" and before in _NICE and nxt != "you":
            return _words(w, k, 2)  # "it would be nice if the dishes cleaned themselves"
        if word in _SAYING and _at(w, j + 1 + (nxt in OBJECT_PRONOUNS - {"you"} or nxt == "people")) in ("to", "how"):
            return _words(w, j, 3)  # "the recipe says to put ...", "the doctor told me to take a walk"
        if word in ACTION_VERBS and before in MODALS | {"can", "cannot"} | NEGATIONS:
            m = k if before not in NEGATIONS else k - 1
            modal_subject = _subject(w, _before_adverbs(w, m))
            negated = before in NEGATIONS
            who = _at(w, _before_adverbs(w, m))
            if _at(w, m) in MODALS and modal_subject is not None and modal_subject != "you" \
                    and not (negated and who in ("i", "we")) and modal_subject != "name":
                return _words(w, _before_adverbs(w, m), j - _before_adverbs(w, m) + 1)  # "my friend 's robot can open"
        if word in HABIT_ADVERBS and _clear_subject(w, j - 1):
            return _words(w, j - 1, 2)  # "he always forgets to turn off the lights"
        if word in THIRD_PERSON and (_subject(w, j - 1) == "relative" or (
                _subject(w, j - 1) in ("pronoun", "np", "family") and nxt not in AUXILIARIES)):
            return _words(w, j - 1, 2)  # "the hotel robot brings towels", "a robot that cooks"
        plural_subject = _subject(w, j - 1) == "relative" or _at(w, j - 1) in ("they", "we", "people") or (
            _subject(w, j - 1) in ("np", "plural") and _plural_noun(w[j - 1]))
        if word in ACTION_VERBS and plural_subject and nxt not in AUXILIARIES:
            return _words(w, j - 1, 2)  # "robots that move chairs", "in my country we take our shoes off"
        if word == "to" and nxt in ACTION_VERBS and before not in _NEED_BEFORE_TO and before != "you" \
                and not (before in _LIKING and _at(w, k - 1) in _WOULD) and not (
                    before == "like" and _at(w, k - 1) in ("would", "'d")):
            return _words(w, j, 2)  # "learning to cook", "it must be hard to carry a fridge"
        if word in ING and before in ("of", "at", "about", "for") and k >= 0:
            return _words(w, k, 2)  # "i 'm scared of leaving the gas on"
        if _is_gerund(word) and nxt in ("is", "was", "saves", "makes", "takes", "can") and j > first:
            return _words(w, j, 2)  # "i think cooking is a form of art"
    return None


# --- the whole test ----------------------------------------------------------------------------

def classify(words) -> SpeechAct:
    """The speech act of normalized words (module docstring: the order of the tests).

    Example: classify("i already closed the window".split()) == SpeechAct("report", "i already closed")
    """
    w = _expand([str(x) for x in words])
    cue = prohibition(w)
    if cue:
        return SpeechAct("prohibition", cue)
    cue = story_or_word(w)
    if cue:
        return SpeechAct("mention", cue)
    asked = question(w)
    told = report(w)
    doubt_from = _opening(w) if asked else (told[1] if told else None)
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
