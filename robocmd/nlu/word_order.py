"""Word orders the lexicon never saw, put in the order it did, before the grammar reads them (robocmd.nlu.rewording).

HuRIC's commands put the verb first and its place after: "take the mug in the kitchen". People also say
1. **a place first**: "in the pantry, can you hand me the flour", "at the porch take the umbrella" -> "can you hand
   me the flour in the pantry": a locative phrase before the command is read after it, where HuRIC has it; so is
   the group a command chooses from ("of the cups on the shelf, bring me two" -> "bring me two of the cups ..."),
   and so is a thing said first, then its pronoun: "the red cup, could you bring it to me" -> "could you bring the
   red cup to me" (a noun phrase alone, and "it" or "them": HuRIC reads "i need my watch find it" with "it", and
   "one" or "some" name part of the thing);
2. **what is done first, said after**: "accompany the guest after meeting her" -> "meet her and accompany the
   guest" (the gerund's verb by WordNet's base form);
3. **"go to X with someone"**: "go to the porch with her" -> "go with her to the porch" (Cotheme, as "come with me
   to the kitchen"); only with a person, since "the room with the red door" is a room;
4. **help someone find or reach a place**: "help the lady find the exit", "help him find his way to the garden",
   "help tom get to the garden" -> "follow the lady to the exit": to help a person find or reach a place the robot
   goes there with them (Cotheme, the person and the place as HuRIC's "follow me to the kitchen");
5. **"let me have X"** -> "give me X" (Giving, the speaker as Recipient), and **"make your way to X"** -> "go to X".

Each is an ``Order``: the positions of the words to keep, in their new order, and what to read at some of them. The
caller moves the words it parses and the words it shows alike, so an element is written from words said (but for
the "to" of "help her find [to] the exit").
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robocmd.nlu.lexicon import LOCATIVES
from robocmd.nlu.trust import LEADING_WORDS

# What opens a command after a place said first: a modal ("can you ..."), "please", or the lexicon's action verb
MODALS = frozenset("can could would will may".split())
COMMAND_OPENERS = MODALS | {"please"}
FRONT_WORDS = LOCATIVES | {"of"}   # a place, or the group a command chooses from ("of the cups, bring me two")
MAX_FRONTED = 8          # words of a place said first ("at the right side of the big table")
GOING = frozenset({"go", "come", "walk"})
# The verbs of "help X find the door", "help X get to the garden"; "his way" after them is no place
HELPED = frozenset({"find", "get", "go", "navigate", "walk", "move", "reach", "make"})
POSSESSIVES = frozenset("his her their my your our the".split())
CLAUSE_ENDS = frozenset({",", "and", "then"})
THING_PRONOUNS = frozenset({"it", "them", "one", "some"})
THING_OPENERS = frozenset("the a an this that these those my your his her our their".split())
PLACE_OPENERS = frozenset("the a an this that my your his her our their to front top".split())  # "next to the sink"
# Words no place holds: a subject, an auxiliary, a modal ("in the box you can find ...")
NO_PLACE = frozenset("i you we he she they it is are was were be been had has have do does did to".split()) | MODALS


@dataclass
class Order:
    """``keep``: positions of the words, in their new order (a position left out is dropped); ``read``: position ->
    the word parsed (and shown) there; ``note``: the trace's {"said", "read_as", "how"}."""
    keep: list[int]
    read: dict[int, str] = field(default_factory=dict)
    note: dict = field(default_factory=dict)

    def apply(self, words: list[str]) -> list[str]:
        return [self.read.get(k, words[k]) for k in self.keep]


def reorder(words: list[str], reader) -> Order | None:
    """The first of the orders (module docstring) that ``words`` have, or None. ``reader``: the
    robocmd.nlu.rewording.Rewording, for the lexicon's verbs (``known``, ``action_verbs``), each frame's verb
    (``stand_in``), ``names_a_person`` and ``is_thing``."""
    start = 0
    while start < len(words) and words[start] in LEADING_WORDS:
        start += 1
    return (_place_first(words, start, reader.action_verbs) or _thing_first(words, start, reader.action_verbs)
            or _after_doing(words, start, reader.meaning.wordnet)
            or _go_to_with(words, reader.names_a_person, reader.known)
            or _help_find(words, reader.names_a_person, reader.stand_in) or _make_way(words, reader.stand_in)
            or _let_me_have(words, reader.stand_in, reader.is_thing))


def _place_first(words: list[str], start: int, action_verbs) -> Order | None:
    """ "in the pantry , can you hand me the flour": the place (a locative, then a determiner: "in french you say"
    is no place) goes after the command's first clause."""
    if start + 1 >= len(words) or words[start] not in FRONT_WORDS or words[start + 1] not in PLACE_OPENERS:
        return None
    found = _said_first(words, start, action_verbs)
    if found is None:
        return None
    end, after, last = found
    return Order([*range(start), *range(after, last), *range(start, end), *range(last, len(words))],
                 note={"said": " ".join(words[start:end]), "read_as": "after the command",
                       "how": f"{'a group to choose from' if words[start] == 'of' else 'a place'} said first: "
                              "read after the command, as HuRIC says it"})


def _thing_first(words: list[str], start: int, action_verbs) -> Order | None:
    """ "the red cup , could you bring it to me" -> "could you bring the red cup to me": a noun phrase said first
    (a determiner, then no verb, subject or auxiliary), then a command whose object is "it" or "them"."""
    found = _said_first(words, start, action_verbs) if start < len(words) and words[start] in THING_OPENERS else None
    if found is None:
        return None
    end, after, last = found
    it = next((i for i in range(after + 1, last) if words[i] in ("it", "them")), None)
    if it is None:
        return None
    return Order([*range(start), *range(after, it), *range(start, end), *range(it + 1, len(words))],
                 note={"said": " ".join(words[start:end]), "read_as": f"for {words[it]!r}",
                       "how": "a thing said first, then its pronoun: read where the pronoun stands"})


def _said_first(words: list[str], start: int, action_verbs) -> tuple[int, int, int] | None:
    """(end, after, last) of a phrase said before the command, ``words[start:end]``: it runs up to "," or the
    command's first word (a modal, "please" or an action verb), at ``after``; the command's first clause ends at
    ``last``. None where a subject, an auxiliary or a modal comes first ("in the experiment the robot had to find
    ..."): a clause, not a phrase."""
    for end in range(start + 2, min(len(words), start + MAX_FRONTED + 2)):
        comma = words[end] == ","
        after = end + comma
        if after < len(words) and (words[after] in COMMAND_OPENERS or words[after] in action_verbs):
            last = next((i for i in range(after + 1, len(words)) if words[i] in CLAUSE_ENDS), len(words))
            return end, after, last
        if comma or words[end] in NO_PLACE:
            return None
    return None


def _after_doing(words: list[str], start: int, wordnet) -> Order | None:
    """ "accompany alex after meeting him" -> "meet him and accompany alex": what is done first is said first."""
    after = next((a for a in range(start + 2, len(words) - 1) if words[a] == "after"), None)
    if after is None or not words[after + 1].endswith("ing") or wordnet is None:
        return None
    base = wordnet.lemma(words[after + 1])
    if base is None or base == words[after + 1] or any(w in CLAUSE_ENDS for w in words[start:after]):
        return None
    end = next((i for i in range(after + 2, len(words)) if words[i] in CLAUSE_ENDS), len(words))
    return Order([*range(start), *range(after + 1, end), after, *range(start, after), *range(end, len(words))],
                 read={after: "and", after + 1: base},
                 note={"said": " ".join(words[after:end]), "read_as": f"{base} ... and",
                       "how": "a clause of what is done first, said after: read first"})


def _go_to_with(words: list[str], names_a_person, known) -> Order | None:
    """ "go to the porch with her" -> "go with her to the porch"; not for a verb the lexicon reads as Cotheme, whose
    order the grammar knows ("come to the studio with me")."""
    for k in range(len(words) - 3):
        if words[k] in GOING and "Cotheme" not in known.get(words[k], {}) and words[k + 1] in ("to", "into") \
                and "with" in words[k + 2:]:
            w = words.index("with", k + 2)
            end = next((i for i in range(w + 1, len(words)) if words[i] in CLAUSE_ENDS), len(words))
            if w + 1 >= end or not names_a_person(words[w + 1:end]) or any(x in CLAUSE_ENDS for x in words[k:w]):
                return None
            return Order([*range(k + 1), *range(w, end), *range(k + 1, w), *range(end, len(words))],
                         note={"said": " ".join(words[k:end]), "read_as": f"{words[k]} with ... to ...",
                               "how": "going to a place with someone: Cotheme"})
    return None


def _help_find(words: list[str], names_a_person, stand_in: dict[str, str]) -> Order | None:
    """ "help the lady find the exit" -> "follow the lady to the exit"; "find her way to", "get to" -> "to"."""
    follow = stand_in.get("Cotheme")
    if follow is None or "help" not in words:
        return None
    k = words.index("help")
    verb = next((i for i in range(k + 2, min(len(words), k + 6)) if words[i] in HELPED), None)
    if verb is None or words[k + 1] in ("me", "us") or not names_a_person(words[k + 1:verb]) or verb + 1 >= len(words):
        return None
    person = [i for i in range(k + 1, verb) if words[i] != "to"]   # "help him to find the door"
    rest = verb + 1
    if words[rest] == "way":
        rest += 1
    elif words[rest + 1:rest + 2] == ["way"] and words[rest] in POSSESSIVES:
        rest += 2                              # "find his way to the garden"
    if rest < len(words) and words[rest] in ("to", "from", "into", "towards", "back"):
        kept = [*range(k + 1), *person, *range(rest, len(words))]
    elif words[verb] in ("find", "reach") and rest == verb + 1:
        kept = [*range(k + 1), *person, verb, *range(rest, len(words))]   # "find the exit" -> "to the exit"
    else:
        return None
    return Order(kept, read={k: follow, verb: "to"},
                 note={"said": " ".join(words[k:rest]), "read_as": f"{follow} ... to",
                       "how": "helping someone find or reach a place: going there with them, Cotheme"})


def _make_way(words: list[str], stand_in: dict[str, str]) -> Order | None:
    """ "make your way to the hall" -> "go to the hall" (Motion); "make way for her" is no going."""
    go = stand_in.get("Motion")
    for k in range(len(words) - 3):
        if go and words[k] == "make" and words[k + 1] in POSSESSIVES and words[k + 2] == "way" \
                and words[k + 3] in ("to", "into", "towards", "back", "over", "down", "up"):
            return Order([i for i in range(len(words)) if i not in (k + 1, k + 2)], read={k: go},
                         note={"said": " ".join(words[k:k + 3]), "read_as": go, "how": "making one's way: Motion"})
    return None


def _let_me_have(words: list[str], stand_in: dict[str, str], is_thing) -> Order | None:
    """ "let me have it" -> "give me it"; a thing only: "let me have a look" is the speaker's."""
    give = stand_in.get("Giving")
    for k in range(len(words) - 3):
        if give and words[k:k + 3] == ["let", "me", "have"] \
                and (words[k + 3] in THING_PRONOUNS or is_thing(words[k + 3:])):
            return Order([i for i in range(len(words)) if i != k + 2], read={k: give},
                         note={"said": "let me have", "read_as": f"{give} me", "how": "a speaker's want: Giving"})
    return None
