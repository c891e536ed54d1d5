"""Words before any method: normalizing, word classes and verb forms, speech acts, added words."""
