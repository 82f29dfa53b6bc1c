"""Text helpers shared by several modules: sentence embeddings for matching phrases to labels and texts."""
