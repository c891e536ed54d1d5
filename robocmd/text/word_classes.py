"""English word classes for the speech-act check and the wrapper words (robocmd.text.speech_act, robocmd.text.wrappers).

Closed classes, like robocmd.nlu.lexicon's but kept here so that the checks do not change with the grammar. A module
of its own, importing nothing, so that training (which strips wrapper words) does not depend on the speech-act rules.
"""

PREPOSITIONS = frozenset(
    "to into onto in inside on at near from for with towards toward next by through along across around over "
    "under below above behind beside besides between via past out off up down within outside of".split())
PARTICLES = frozenset("on off up down out in away back around here there left right forward forwards backward "
                      "backwards straight slowly quickly fast carefully closely fully everywhere close".split())
# Typed forms that normalize leaves whole ("dont", "ive", "u"): split as the clitic would be.
JOINED = {
    "dont": "do n't", "didnt": "did n't", "doesnt": "does n't", "cant": "ca n't", "wont": "wo n't",
    "shouldnt": "should n't", "mustnt": "must n't", "couldnt": "could n't", "wouldnt": "would n't",
    "isnt": "is n't", "arent": "are n't", "wasnt": "was n't", "werent": "were n't", "havent": "have n't",
    "hasnt": "has n't", "hadnt": "had n't", "ive": "i 've", "im": "i 'm", "youre": "you 're",
    "theyre": "they 're", "hes": "he 's", "shes": "she 's", "whos": "who 's", "theres": "there 's",
    "cannot": "can not", "u": "you", "pls": "please", "plz": "please",
}
# Words before the sentence proper: address, politeness, hesitation (one word or two).
FILLERS = frozenset("please robot hey hi hello no oh wait ok okay but and just so well um uh sorry now then "
                    "also actually listen alright yes yeah".split())
FILLER_PAIRS = frozenset({("hold", "on"), ("not", "now"), ("forget", "it"), ("excuse", "me"), ("never", "mind"),
                          ("i", "said")})
# Words after which a new clause (and so an imperative) may begin.
CLAUSE_WORDS = frozenset("and then now so but or also first next please robot no".split())
COORDINATORS = frozenset("and or then but".split())

SUBJECT_PRONOUNS = frozenset("i he she we they it someone somebody everyone everybody nobody anyone anybody "
                             "people one".split())
OBJECT_PRONOUNS = frozenset("me us him her them it you".split())
RELATIVES = frozenset("who that which".split())
# Nouns for people that are a subject without a determiner ("mom closed the door"), never an address.
FAMILY = frozenset("mom mum mommy mummy mother dad daddy father grandma grandpa granny gran grandmother "
                   "grandfather".split())
DETERMINERS = frozenset("the a an my your his her our their its this that these those some every each all "
                        "both no any another".split())
NEGATIONS = frozenset({"not", "n't"})
MODALS = frozenset("can could would will may might must shall should wo ca 'll 'd".split())
BE = frozenset("am is are was were be been being 'm 're 's".split())
HAVE = frozenset("have has had 've".split())
AUXILIARIES = BE | HAVE | MODALS | frozenset("do does did".split())
# Adverbs that may stand between a subject and its verb.
ADVERBS = frozenset("already just also never always often usually sometimes really finally accidentally even "
                    "still only actually recently ever all both again probably once".split())
HABIT_ADVERBS = frozenset("always usually often sometimes never rarely seldom normally generally".split())
TIME_CUES = frozenset("yesterday ago already just earlier last again recently before tonight".split())
WH_WORDS = frozenset("who whom whose why when where what how which".split())
# Verbs of saying: "i told you not to", "my mom told me to clean my room".
SAYING = frozenset("say says said tell tells told ask asks asked remind reminds reminded teach teaches taught "
                   "warn warns warned".split())
