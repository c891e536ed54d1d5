"""The decoding loop every LLM method shares: forward passes, drafts, the command grammar's constraint."""
