"""Robot layer: what skills program against. Knows nothing of trees, skills or backends."""
