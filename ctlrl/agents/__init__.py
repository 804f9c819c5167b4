"""Controllers: the classical LQR baseline now; the batched deep-RL agents join here."""
