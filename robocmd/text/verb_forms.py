"""The forms of the verbs of robot actions, for telling a command's imperative from a report or a mention.

``robocmd.text.speech_act`` needs to know that "took" is a past tense, "taken" a participle, "taking" an
-ing form and "takes" a third-person present of an action verb. The list is explicit: the verbs
of HuRIC's lexical units (bring, take, find, follow, ...) and the household actions a person may
tell a robot about (cook, clean, wash, ...). Irregular forms are written out; regular ones come
from ``regular_forms``, a small function of English spelling.

Forms with another common use are kept apart in ``AMBIGUOUS_PAST``: "put", "set", "shut", "let",
"cut" are the base form too (an imperative in "put the cup in the sink"), "left" is a direction
("on your left"), "come" and "run" are the participles of verbs whose base they equal. A report
rule accepts them only with a clear subject (robocmd.text.speech_act).

Example:
    >>> "took" in PAST, "taken" in PARTICIPLE, "taking" in ING, "takes" in THIRD_PERSON
    (True, True, True, True)
    >>> regular_forms("drop")
    ('dropped', 'dropping', 'drops')
"""

from __future__ import annotations

# Verbs a person asks a robot to do, or tells it that someone did: HuRIC's lexical units first,
# then household actions. "do", "have", "be" are auxiliaries here, never actions.
ACTION_VERBS = frozenset("""
    activate attach bring carry catch check clean close come connect control cook deliver disconnect
    drive drop enter fetch find follow get give go grab grasp hang inspect leave let look move open pass
    pick place put reach release remove restart search see start stop switch take turn veer walk watch
    boil bake break buy charge chop climb collect cover cut dry dust empty feed fill fix fold fry gather hand
    heat help hide hold iron keep knock lift load lock lower make mop pack plug pour press pull push raise
    repair replace return run send serve set shut slice spill store sweep throw tidy touch unload unlock
    unpack unplug use vacuum wash water wipe
""".split())

# base -> (past, participle), where either is not base + "ed".
IRREGULAR = {
    "bring": ("brought", "brought"), "buy": ("bought", "bought"), "break": ("broke", "broken"),
    "catch": ("caught", "caught"), "come": ("came", "come"), "cut": ("cut", "cut"),
    "drive": ("drove", "driven"), "feed": ("fed", "fed"), "find": ("found", "found"),
    "get": ("got", "gotten"), "give": ("gave", "given"), "go": ("went", "gone"), "hang": ("hung", "hung"),
    "hide": ("hid", "hidden"), "hold": ("held", "held"), "keep": ("kept", "kept"), "leave": ("left", "left"),
    "let": ("let", "let"), "make": ("made", "made"), "put": ("put", "put"), "run": ("ran", "run"),
    "see": ("saw", "seen"), "send": ("sent", "sent"), "set": ("set", "set"), "shut": ("shut", "shut"),
    "sweep": ("swept", "swept"), "take": ("took", "taken"), "throw": ("threw", "thrown"),
}
# "got" is a participle too ("i 've got the keys" is British for having them; still a perfect form)
_EXTRA_PARTICIPLES = {"got"}

# Verbs that double their last consonant before -ed / -ing (English spelling has no rule a short
# function gets right for every verb: "open" -> "opened", "drop" -> "dropped").
_DOUBLING = frozenset("drop grab plug unplug mop stop chop shut cut put set let get run control".split())

# Forms that are also a base form, a direction or another verb's base: reports accept them only
# with a clear subject (robocmd.text.speech_act).
AMBIGUOUS_PAST = frozenset("put set shut let cut left come run".split())


def regular_forms(base: str) -> tuple[str, str, str]:
    """(past = participle, -ing, third person) of a verb by the spelling rules.

    Example: regular_forms("close") == ("closed", "closing", "closes");
             regular_forms("tidy") == ("tidied", "tidying", "tidies"); regular_forms("switch")[2] == "switches"
    """
    consonant_y = base.endswith("y") and len(base) > 1 and base[-2] not in "aeiou"
    if base in _DOUBLING:
        past, ing = base + base[-1] + "ed", base + base[-1] + "ing"
    elif consonant_y:
        past, ing = base[:-1] + "ied", base + "ing"
    elif base.endswith("e") and not base.endswith("ee"):
        past, ing = base + "d", base[:-1] + "ing"
    else:
        past, ing = base + "ed", base + "ing"
    if consonant_y:
        third = base[:-1] + "ies"
    elif base.endswith(("s", "sh", "ch", "x", "z", "o")):
        third = base + "es"
    else:
        third = base + "s"
    return past, ing, third


def _forms() -> tuple[frozenset, frozenset, frozenset, frozenset]:
    past, participle, ing, third = set(), set(), set(), set()
    for base in ACTION_VERBS:
        regular_past, regular_ing, regular_third = regular_forms(base)
        simple_past, perfect = IRREGULAR.get(base, (regular_past, regular_past))
        past.add(simple_past)
        participle.add(perfect)
        ing.add(regular_ing)
        third.add(regular_third)
    return frozenset(past), frozenset(participle | _EXTRA_PARTICIPLES), frozenset(ing), frozenset(third)


PAST, PARTICIPLE, ING, THIRD_PERSON = _forms()
# A past or participle that can be nothing else: a sure sign of a finished action.
PAST_ONLY = (PAST | PARTICIPLE) - AMBIGUOUS_PAST - ACTION_VERBS
