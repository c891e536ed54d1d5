"""How people say a command, in the words the grammar reads: verbs by meaning, a want of a thing, going with or meeting
someone.

The lexicon holds the verbs and constructions of HuRIC's training commands. People say the same things otherwise:
"trail the man" (follow), "hand me the cup" (give), "I'd like the cup" (bring me the cup), "go with her"
(accompany her). ``Rewording.read`` gives the grammar the words it knows for them, one for one, so every span keeps
its position: the parse runs over ``words``, and the command's elements are written from ``shown``, the words as
said (with the speaker's "i" where the grammar read "me"). What was reworded is in ``notes``, for the trace.

1. **A verb the lexicon does not list**, where a verb stands (the first word of a clause, after its address and
   politeness, or the word after "you" of "can you"), is read as a verb of the lexicon that means the same:
   FrameNet's lexical units of the frame first (grammars/frame_lexical_units.tsv: "hand" is Giving's), then
   WordNet's senses (robocmd.nlu.verb_meaning: "tote" is a way to "carry"). The frame's own most frequent verb
   stands in for it (one that evokes that frame alone, where the lexicon has one).
2. **A speaker's want of a thing**, spoken to the robot: "i want", "i need", "i would like", "i 'd like", "can i
   have", "could i get", ... then a noun phrase whose head is a thing (WordNet's first sense of it names an
   artefact, a food, an object, ...: robocmd.grounding.meaning.THING_LEXNAMES) is a request to bring it: Bringing,
   the speaker as Beneficiary, as HuRIC annotates "get me some". Only when no action verb follows: "i need some
   toilet paper can you get me some" is its request, as HuRIC reads it; "i need some sleep" and "i want to go" are
   no want of a thing.
3. **Going with someone**: "go with X" and "stay with X" ("go with" a person wherever it stands) read as HuRIC's
   "come with X" (Cotheme "with X"), and
   "walk" right before a person as Cotheme's verb ("walk her to the door"), as "show" is before a person and a way
   or a place ("show her the way to the door": to guide her).
4. **Meeting someone**: "meet X" and "join X", X a person, read as "find X": to meet someone the robot first finds
   them where they are (Locating, the person its Sought_entity).

First of all, a word order HuRIC never has is put in the order it has (robocmd.nlu.word_order: "in the pantry, hand
me the flour", "help her find the exit").

    >>> reader = Rewording.from_lexicon(lexicon, tags)                 # doctest: +SKIP
    >>> reader.read("please hand me the cup".split()).words             # doctest: +SKIP
    ['please', 'give', 'me', 'the', 'cup']
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

from robocmd.grounding.meaning import THING_LEXNAMES
from robocmd.grounding.wordnet import WordNet
from robocmd.language.command import GRAMMARS_DIR
from robocmd.nlu.lexicon import LOCATIVES, PARTICLES, head_word, load_prior_verbs
from robocmd.nlu.slips import one_slip_in
from robocmd.nlu.trust import LEADING_WORDS, STATEMENT_FRAMES
from robocmd.nlu.verb_meaning import VerbMeaning
from robocmd.nlu.word_order import reorder

LEXICAL_UNITS = GRAMMARS_DIR / "frame_lexical_units.tsv"
OPEN_CLASS = frozenset({"WORD", "NOUN"})   # the tagger's tags of a word no grammar terminal names
# Words after which a clause begins: its verb comes next ("the cup is on the shelf, please hand it to me")
CLAUSE_STARTS = frozenset({"and", "then", ",", "also", "please"})
# The opening of a speaker's want of a thing, as words (robocmd.nlu.tagger.tokenize splits "i'd" into "i 'd")
WANTS = tuple(tuple(w.split()) for w in (
    "i want", "i need", "i would like", "i 'd like", "i would love", "i 'd love", "i 'll have", "i will have",
    "i 'll take", "can i have", "could i have", "may i have", "can i get", "could i get", "can i please have",
    "could i please have", "i really want", "i really need", "i would really like", "i 'd really like"))
# Verbs that take a bare verb after them, whose command it is: "go get the cup", "come see the door"
SERIAL_VERBS = frozenset({"go", "come"})
# Verbs of going with someone ("go with her"), and the preposition after them
WITH_VERBS = frozenset({"go", "stay", "walk"})
PERSON_WORDS = frozenset({"me", "him", "her", "us", "them"})
# Verbs of meeting someone, whom the robot must find first ("meet robin at the sink and follow her")
MEETING_VERBS = frozenset({"meet", "join"})
# Frames with an element that is a person, whom a name right after the verb names ("lead robin", "hand jordan the cup")
PERSON_FRAMES = frozenset({"Cotheme", "Giving"})


@dataclass(frozen=True)
class Reworded:
    """The words the grammar parses (``words``), the words as said at the same positions (``shown``), and one note
    per rewording: {"said": ..., "read_as": ..., "how": ...}."""
    words: list[str]
    shown: list[str]
    notes: list[dict] = field(default_factory=list)


class Rewording:
    """Reads ``words`` into the lexicon's words (module docstring). ``known``: the lexicon's verbs -> frames;
    ``units``: verb -> frames of FrameNet's lexical units; ``tags``: a word's grammar terminals (the tagger's);
    ``is_thing``: whether a noun phrase names a thing (None: every one does); ``vocabulary``: the words the lexicon
    saw inside elements, which a slip of the keys is read as (with the verbs' words)."""

    def __init__(self, known: dict[str, dict[str, int]], units: dict[str, list[str]],
                 tags: Callable[[str], frozenset], is_thing: Callable[[list[str]], bool] | None = None,
                 vocabulary: Iterable[str] = ()):
        self.known = known
        self.tags = tags
        self.is_thing = is_thing or (lambda phrase: True)
        self.action_verbs = {v for v, frames in known.items() if set(frames) - STATEMENT_FRAMES}
        self.stand_in = _stand_ins(known)
        self.units = {verb: frames[0] for verb, frames in units.items()
                      if verb not in known and frames[0] in self.stand_in}
        self.meaning = VerbMeaning.default(self.action_verbs)
        self.vocabulary = frozenset(w for v in known for w in v.split()) | frozenset(vocabulary)

    @classmethod
    def from_lexicon(cls, lexicon: dict, tags: Callable[[str], frozenset], units: str | Path = LEXICAL_UNITS,
                     is_thing: Callable[[list[str]], bool] | None = None) -> Rewording:
        return cls(lexicon["verbs"], load_prior_verbs(units), tags, is_thing, lexicon.get("span_words", ()))

    def read(self, words: list[str]) -> Reworded:
        order = reorder(words, self)
        words = order.apply(words) if order else words  # a word order HuRIC never has (robocmd.nlu.word_order)
        parsed, shown, notes = list(words), list(words), [order.note] if order else []
        self._slips(parsed, shown, notes)
        if self._want(parsed, shown, notes):
            return Reworded(parsed, shown, notes)
        for k in self._verb_positions(words):
            (self._go_with(parsed, k, notes) or self._meets_someone(parsed, k, notes)
             or self._moves_a_thing(parsed, k, notes) or self._verb(parsed, k, notes))
        return Reworded(parsed, shown, notes)

    # -- where a verb stands

    def _verb_positions(self, words: list[str]) -> list[int]:
        """The positions where a clause's verb stands: the first word after the address and politeness, the word
        after a clause separator, the word after the "you" of "can you" / "could you please" or "you to", and "go"
        before "with" and a person."""
        positions, k = [], 0
        while k < len(words) and words[k] in LEADING_WORDS:
            k += 1
        positions.append(k)
        for i, w in enumerate(words[:-1]):
            if w in CLAUSE_STARTS or (w == "you" and i and "MODAL" in self.tags(words[i - 1])) \
                    or (w == "to" and i and words[i - 1] == "you"):   # "i need you to meet her"
                j = i + 1 + (words[i + 1] == "please" if i + 1 < len(words) else 0)
                positions.append(j)
        # "go with" a person, wherever it stands: "find her at the door go with her"
        positions += [i for i, w in enumerate(words[:-2]) if w in WITH_VERBS and words[i + 1] == "with"
                      and self.names_a_person(words[i + 2:])]
        # a verb after "go" of "go get the cup" (the grammar's lead word): the command is the second verb's
        positions += [p + 1 for p in positions if p + 1 < len(words) and words[p] in SERIAL_VERBS
                      and self.tags(words[p + 1]) == OPEN_CLASS]
        return sorted({p for p in positions if p < len(words)})

    def _phrasal(self, words: list[str], k: int, notes: list[dict]) -> bool:
        """A phrasal verb of a listed verb that WordNet reads as another frame's: "go after her" (chase) -> "please
        follow her"."""
        if (k + 2 >= len(words) or words[k] not in self.known or f"{words[k]} {words[k + 1]}" in self.known
                or words[k + 1] in LOCATIVES):  # "go in the kitchen" is a place to go to
            return False
        match = self.meaning.match(f"{words[k]}_{words[k + 1]}", first_sense=True)
        if match is None or set(self.known[match.known]) & set(self.known[words[k]]):
            return False
        frames = self.known[match.known]
        frame = max(sorted(frames), key=frames.get)
        said = f"{words[k]} {words[k + 1]}"
        words[k], words[k + 1] = "please", self.stand_in[frame]
        notes.append({"said": said, "read_as": words[k + 1], "how": f"{match.how}: {match.known!r}, {frame}"})
        return True

    def _verb(self, words: list[str], k: int, notes: list[dict]) -> bool:
        word = words[k]
        if self._phrasal(words, k, notes):
            return True
        if word in self.known or self.tags(word) != OPEN_CLASS:
            return False
        frame = self.units.get(word)
        if frame is not None:
            how = f"FrameNet: a lexical unit of {frame}"
        else:
            match = self.meaning.match(word)
            if match is None:
                return False
            frames = {f: n for f, n in self.known[match.known].items() if f not in STATEMENT_FRAMES}
            frame = max(sorted(frames), key=frames.get)
            how = f"{match.how}: {match.known!r}, {frame}"
        if not self._takes_object(words, k, frame):
            return False
        words[k] = self.stand_in[frame]
        notes.append({"said": word, "read_as": words[k], "how": how})
        return True

    def _takes_object(self, words: list[str], k: int, frame: str) -> bool:
        """Whether what follows the verb at ``k`` reads as its object or its phrases: nothing, a word the grammar
        knows (a determiner, a pronoun, a preposition, a particle) or one the lexicon saw in an element; or, for a
        frame whose element is a person, a name ("lead robin to the sofa"). "push force origin main" is no command."""
        if k + 1 >= len(words):
            return True
        after = words[k + 1]
        return (bool(self.tags(after) - OPEN_CLASS) or after in PARTICLES or after in self.vocabulary
                or frame in PERSON_FRAMES)

    def _moves_a_thing(self, words: list[str], k: int, notes: list[dict]) -> bool:
        """ "move the bag to the shelf": a verb the lexicon reads as Motion, and as Bringing at least once (training
        saw it with a thing to carry: no "go the bathroom", a slip for "go to"), with a thing as its object (after a
        determiner, or a bare noun before "from" or "to": "move pringles to the shelf"), moves that thing: Bringing,
        as HuRIC annotates "move the trash bin from the kitchen to the studio". Motion's Theme is the one who moves
        (HuRIC's every one is "you"), said before the verb."""
        stand_in = self.stand_in.get("Bringing")
        frames = self.known.get(words[k], {})
        if stand_in is None or not frames.get("Bringing") or max(sorted(frames), key=frames.get) != "Motion" \
                or k + 2 >= len(words) \
                or not (words[k + 1] in OBJECT_DETERMINERS or self._bare_noun(words, k + 1)) \
                or not self.is_thing(_noun_phrase(words[k + 1:])):
            return False
        notes.append({"said": words[k], "read_as": stand_in, "how": "a verb of motion with a thing as its object: "
                                                                    "Bringing"})
        words[k] = stand_in
        return True

    def _bare_noun(self, words: list[str], k: int) -> bool:
        """ "move pringles from the shelf": a word no grammar terminal names, then where it is moved from or to."""
        return (self.tags(words[k]) == OPEN_CLASS and words[k] not in PARTICLES and k + 1 < len(words)
                and words[k + 1] in ("from", "to"))

    def _go_with(self, words: list[str], k: int, notes: list[dict]) -> bool:
        """ "go with her" -> "come with her"; "walk her to the door" -> "follow her to the door"."""
        stand_in = self.stand_in.get("Cotheme")
        if stand_in is None or words[k] not in WITH_VERBS | {"show"} or k + 1 >= len(words):
            return False
        if words[k] == "show" and self._shows_the_way(words, k):
            said = "show"
            words[k] = stand_in
        elif words[k + 1] == "with" and k + 2 < len(words):
            if words[k] == "come" or "come" not in self.known:
                return False
            said = f"{words[k]} with"
            stand_in = words[k] = "come"  # HuRIC's way to say it: "come with me", Cotheme "with me"
        elif words[k] == "walk" and words[k + 1] in PERSON_WORDS:
            said = "walk"
            words[k] = stand_in
        else:
            return False
        notes.append({"said": said, "read_as": stand_in, "how": "going with someone: Cotheme"})
        return True

    def _meets_someone(self, words: list[str], k: int, notes: list[dict]) -> bool:
        """ "meet robin at the sink and follow her" -> "find robin at the sink and follow her": to meet or join someone
        the robot finds them where they are (Locating, the person its Sought_entity). "meet with" and "meet up with"
        too; what follows must name a person ("meet the deadline", "join the two cables" name no one to find)."""
        stand_in = self.stand_in.get("Locating")
        if stand_in is None or words[k] not in MEETING_VERBS or words[k] in self.known:
            return False
        lead = 2 if words[k + 1:k + 3] == ["up", "with"] else 1 if words[k + 1:k + 2] == ["with"] else 0
        person = k + 1 + lead
        if not self.names_a_person(words[person:]):
            return False
        said = " ".join(words[k:person])
        words[k:person] = [*["please"] * lead, stand_in]
        notes.append({"said": said, "read_as": stand_in, "how": "meeting someone: finding them, Locating"})
        return True

    def names_a_person(self, words: list[str]) -> bool:
        """Whether ``words`` open with a person: a pronoun of one, a name (a word neither the grammar nor the lexicon
        knows: "robin", "zorblax"), or a noun phrase whose noun WordNet first knows as a person ("the guest")."""
        if not words:
            return False
        if words[0] in PERSON_WORDS or self.tags(words[0]) == OPEN_CLASS and words[0] not in self.vocabulary:
            return True
        wordnet = WordNet.default()
        if wordnet is None or words[0] not in OBJECT_DETERMINERS:
            return False
        senses = wordnet.senses(head_word(_noun_phrase(words[1:])))
        return bool(senses) and wordnet.synset(senses[0]).lexname == "noun.person"

    def _shows_the_way(self, words: list[str], k: int) -> bool:
        """ "show her the way to the door", "show jordan to the sofa", "show him where the sink is": to show a person
        a way or a place is to guide them. "show me the red cups" shows things: no action the robot has."""
        if k + 2 >= len(words):
            return False
        person, after = words[k + 1], words[k + 2:]
        if not (person in PERSON_WORDS - {"me", "us"} or self.tags(person) == OPEN_CLASS and person not in self.vocabulary):
            return False
        return after[:2] == ["the", "way"] or after[0] in ("to", "where", "around")

    # -- a slip of the keys

    def _slips(self, words: list[str], shown: list[str], notes: list[dict]) -> None:
        """A word that neither the grammar, the lexicon nor WordNet knows, of slips.MIN_SLIP_LENGTH letters or more, and one
        slip (a letter left out, added, changed, or two swapped) away from exactly one word the lexicon knows, is read,
        and shown, as that word: "the kitchen dawer" -> "the kitchen drawer". Only where it is the sentence's one
        such word: several are another language, not slips."""
        found = one_slip_in(words, self.vocabulary, lambda w: self.tags(w) == OPEN_CLASS and w not in self.vocabulary)
        if found is not None:
            k, word = found
            notes.append({"said": words[k], "read_as": word, "how": "one slip from a word the lexicon knows"})
            words[k] = shown[k] = word

    # -- a want of a thing

    def _want(self, words: list[str], shown: list[str], notes: list[dict]) -> bool:
        """ "i 'd like the red cup" -> "please bring me the red cup", shown with "i" for "me"."""
        bring = self.stand_in.get("Bringing")
        start = 0
        while start < len(words) and words[start] in LEADING_WORDS:
            start += 1
        want = next((w for w in sorted(WANTS, key=len, reverse=True) if tuple(words[start:start + len(w)]) == w), None)
        if bring is None or want is None:
            return False
        rest = words[start + len(want):]
        if not rest or rest[0] in ("to", "you", "it", "that", "this") or "PREP" in self.tags(rest[0]):
            return False  # "i want to go", "i need you to ...", "i need it"
        if any(w in self.action_verbs for w in rest):
            return False  # a want followed by its own request: the request is the command
        if not self.is_thing(rest):
            return False
        end = start + len(want)
        me = words.index("i", start)
        fill = ["please"] * (len(want) - 2)
        words[start:end] = [*fill, bring, "me"]
        shown[start:end] = [*words[start:end - 1], shown[me]]
        notes.append({"said": " ".join(want), "read_as": f"{bring} me", "how": "a want of a thing: Bringing"})
        return True


def _stand_ins(known: dict[str, dict[str, int]]) -> dict[str, str]:
    """Per frame, the one-word verb that stands in for a verb read as that frame: its most frequent verb among those
    that evoke it alone, else its most frequent verb."""
    best: dict[str, tuple] = {}
    for verb, frames in known.items():
        if " " in verb:
            continue
        for frame, n in frames.items():
            key = (len(frames) == 1, n, verb)
            if frame not in best or key > best[frame]:
                best[frame] = key
    return {frame: key[2] for frame, key in best.items()}


# What a speaker may want brought: the senses of things a map holds, but people and animals, places and body parts;
# with the top-level senses, belongings and measures ("an object", "my things", "a mug" of tea)
WANTED_LEXNAMES = (THING_LEXNAMES - {"noun.person", "noun.animal", "noun.location", "noun.body"}) | {
    "noun.Tops", "noun.possession", "noun.quantity"}
WANT_SENSES = 3   # a noun's senses that count, most frequent first ("book" is a text first, a volume second)
# A noun whose most frequent sense is one of these names no thing, whatever its rarer senses ("a break", "some rest")
ABSTRACT_LEXNAMES = frozenset({"noun.act", "noun.state", "noun.event", "noun.time", "noun.feeling", "noun.cognition",
                               "noun.motive", "noun.process", "noun.relation", "noun.attribute", "noun.phenomenon"})
# The nouns English uses for a thing not named ("the smallest thing", "that item"), whatever their first sense
PLACEHOLDERS = frozenset({"thing", "things", "item", "items", "object", "objects", "stuff", "one", "ones", "something"})


def is_thing(phrase: list[str]) -> bool:
    """Whether a noun phrase names a thing a robot can bring: its head (``head_word``) is a placeholder noun, or one
    of WordNet's first WANT_SENSES senses of it names a thing (WANTED_LEXNAMES) and the first is no act, state or time
    (ABSTRACT_LEXNAMES); a phrase with a word WordNet does not know names a product ("the choco flakes"). "some
    sleep", "help", "a break" and "a hug" are no things."""
    head = head_word(phrase)
    if head in PLACEHOLDERS:
        return True
    wordnet = WordNet.default()
    if wordnet is None:
        return True
    words = phrase[:phrase.index(head) + 1] if head in phrase else phrase
    if any(not wordnet.senses(w) for w in words if w.isalpha() and w not in CLOSED_WORDS):
        return True
    kinds = [wordnet.synset(o).lexname for o in wordnet.senses(head)[:WANT_SENSES]]
    return bool(kinds) and kinds[0] not in ABSTRACT_LEXNAMES and any(k in WANTED_LEXNAMES for k in kinds)


# Determiners that open a verb's object ("move THE bag"), not a place ("move to", "move forward") or the mover
OBJECT_DETERMINERS = frozenset("the a an this that these those my your his her our their some".split())


def _noun_phrase(words: list[str]) -> list[str]:
    """The noun phrase that opens ``words``: up to the first preposition, or the end ("the bag from the shelf")."""
    for i, word in enumerate(words):
        if i and word in NP_ENDS:
            return words[:i]
    return words


NP_ENDS = frozenset("to into onto in on at from for with towards toward near by over under and then".split())


# Words of a noun phrase that WordNet does not list as nouns, and that say nothing of what it names
CLOSED_WORDS = frozenset("the a an some any my your his her our their this that these those more most".split())
