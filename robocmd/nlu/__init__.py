"""The grammar NLU (grammar_nlu): lexicon, grammar, Earley forest, scoring, trust gate."""
