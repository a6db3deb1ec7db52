"""`reference`: the exact per-pixel answer every technique is measured against
(:mod:`.technique`)."""
