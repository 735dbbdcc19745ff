"""Learned pieces: deviation domains, F/T datasets from simulation, SVM classifiers and their searches."""
