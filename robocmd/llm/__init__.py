"""The LLM side: loading models, training adapters, prompts, and the LLM methods."""
