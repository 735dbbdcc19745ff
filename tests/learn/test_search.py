"""The searches' fitness: a population's points evaluated together give what cross_val_score gives, bit for bit."""

from __future__ import annotations

import numpy as np
from sklearn.model_selection import cross_val_score

from pih.learn.search import Fitness, svm_pipeline


def test_a_populations_points_score_as_cross_val_score_does() -> None:
    rng = np.random.default_rng(3)
    X = rng.normal(size=(120, 2))
    y = (X[:, 0] + 0.5 * X[:, 1] > 0).astype(int) + 2 * (X[:, 1] > 0.8)
    points = [(1.0, 0.5), (100.0, 50.0), (0.1, 3.0), (1.0, 0.5)]  # a repeat, as a GA population has
    for jobs in (1, 2):
        fitness = Fitness(X, y, folds=3, seed=7, jobs=jobs)
        scores = fitness.many(points)
        expected = [float(cross_val_score(svm_pipeline(C, g), X, y, cv=fitness.cv).mean()) for C, g in points]
        assert scores == expected  # exactly: the same folds, fits and mean
        assert len(fitness.cache) == 3 and fitness(100.0, 50.0) == expected[1]
