"""HuRIC and the other data sets: reading, splitting, the non-commands, JSONL files."""
