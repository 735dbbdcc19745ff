"""Hyperparameter searches for the RBF SVM: C and gamma in (0, 100], fitness = cross-validated accuracy.

GA and PSO come from pymoo, the grid from scikit-learn; none is hand-written. Each search sees the same
fitness: mean accuracy over the same stratified, seeded folds of the training set, normalised to [0, 1]
inside each fold (MinMaxScaler in the pipeline, so no fold sees another's range).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from joblib import Parallel, delayed
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.algorithms.soo.nonconvex.pso import PSO
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.operators.crossover.pntx import TwoPointCrossover
from pymoo.operators.mutation.bitflip import BitflipMutation
from pymoo.operators.sampling.rnd import BinaryRandomSampling
from pymoo.optimize import minimize
from pymoo.termination.default import DefaultSingleObjectiveTermination
from sklearn.model_selection import GridSearchCV, StratifiedKFold
from sklearn.pipeline import Pipeline, make_pipeline
from sklearn.preprocessing import MinMaxScaler
from sklearn.svm import SVC

from pih.learn.config import GASearch, GridSearch, PSOSearch

UPPER = 100.0
Progress = Callable[[int, int], None]  # (done, total): generations, iterations or grid points


def svm_pipeline(C: float, gamma: float) -> Pipeline:
    return make_pipeline(MinMaxScaler(), SVC(C=C, gamma=gamma, kernel="rbf"))


@dataclass
class SearchResult:
    method: str
    C: float
    gamma: float
    cv_accuracy: float
    evaluations: int  # distinct (C, gamma) points this search evaluated
    history: list[float] = field(default_factory=list)  # best fitness after each generation / grid point


def fold_accuracy(C: float, gamma: float, X: np.ndarray, y: np.ndarray, train: np.ndarray, test: np.ndarray) -> float:
    """One fold's held-out accuracy of (C, gamma): what `cross_val_score` computes for that fold."""
    return float(svm_pipeline(C, gamma).fit(X[train], y[train]).score(X[test], y[test]))


class Fitness:
    """Cross-validated accuracy of (C, gamma), cached: binary-coded GAs revisit the same points often.

    `many` evaluates a whole population's new points at once, every (point, fold) one task for the `jobs`
    workers: one point's five folds on two cores leave a core idle a sixth of the time, a population's do not.
    The values are those of `cross_val_score` on the same folds, bit for bit (tests/learn/test_search.py)."""

    def __init__(self, X: np.ndarray, y: np.ndarray, *, folds: int, seed: int, jobs: int) -> None:
        self.X, self.y, self.jobs = X, y, jobs
        self.cv = StratifiedKFold(n_splits=folds, shuffle=True, random_state=seed)
        self.splits = list(self.cv.split(X, y))
        self.cache: dict[tuple[float, float], float] = {}

    def __call__(self, C: float, gamma: float) -> float:
        return self.many([(C, gamma)])[0]

    def many(self, points: list[tuple[float, float]]) -> list[float]:
        """The CV accuracy of each point, the uncached ones evaluated together."""
        keys = [(float(C), float(gamma)) for C, gamma in points]
        new = list(dict.fromkeys(k for k in keys if k not in self.cache))
        if new:
            tasks = [delayed(fold_accuracy)(*key, self.X, self.y, train, test)
                     for key in new for train, test in self.splits]  # fmt: skip
            scores = Parallel(n_jobs=self.jobs)(tasks) if self.jobs != 1 else [t[0](*t[1], **t[2]) for t in tasks]
            folds = len(self.splits)
            for i, key in enumerate(new):
                self.cache[key] = float(np.asarray(scores[i * folds : (i + 1) * folds]).mean())
        return [self.cache[k] for k in keys]


class _SVMProblem(Problem):
    def __init__(self, fitness: Fitness, decode: Callable[[np.ndarray], tuple[float, float]], **kwargs) -> None:
        super().__init__(n_obj=1, **kwargs)
        self.fitness, self.decode = fitness, decode

    def _evaluate(self, X: np.ndarray, out: dict, *args, **kwargs) -> None:
        out["F"] = -np.array(self.fitness.many([self.decode(x) for x in X]))


def decode_bits(bits: np.ndarray) -> tuple[float, float]:
    """Two unsigned binary numbers (C first) mapped onto (0, 100]: value = 100·(k + 1) / 2^bits."""
    half = len(bits) // 2
    weights = 2 ** np.arange(half - 1, -1, -1)
    c, g = (int(np.dot(bits[i * half : (i + 1) * half].astype(int), weights)) for i in (0, 1))
    return UPPER * (c + 1) / 2**half, UPPER * (g + 1) / 2**half


class _Generations(Callback):
    """Tells `on_step(generation, most)` after each generation of a pymoo search."""

    def __init__(self, on_step: Progress | None, most: int) -> None:
        super().__init__()
        self.on_step, self.most = on_step, most

    def notify(self, algorithm) -> None:
        if self.on_step is not None:
            self.on_step(int(algorithm.n_gen), self.most)


def _termination(generations: int, patience: int) -> DefaultSingleObjectiveTermination:
    return DefaultSingleObjectiveTermination(ftol=1e-4, period=patience, n_max_gen=generations)


def _history(res) -> list[float]:
    return [float(-entry.opt.get("F").min()) for entry in res.history] if res.history else []


def ga_search(fitness: Fitness, spec: GASearch, *, seed: int, on_step: Progress | None = None) -> SearchResult:
    """Binary coding, tournament selection, two-point crossover, bit-flip mutation (pymoo GA)."""
    before = len(fitness.cache)
    problem = _SVMProblem(fitness, decode_bits, n_var=2 * spec.bits, xl=0, xu=1, vtype=bool)
    algorithm = GA(
        pop_size=spec.population,
        sampling=BinaryRandomSampling(),
        crossover=TwoPointCrossover(),
        mutation=BitflipMutation(),
        eliminate_duplicates=True,
    )
    res = minimize(problem, algorithm, _termination(spec.generations, spec.patience), seed=seed, save_history=True,
                   callback=_Generations(on_step, spec.generations))  # fmt: skip
    C, gamma = decode_bits(res.X)
    return SearchResult("ga", C, gamma, fitness(C, gamma), len(fitness.cache) - before, _history(res))


def pso_search(fitness: Fitness, spec: PSOSearch, *, seed: int, on_step: Progress | None = None) -> SearchResult:
    """Particle swarm over the box [100/1024, 100]² (pymoo PSO with its adaptive inertia)."""
    low = UPPER / 1024
    before = len(fitness.cache)
    problem = _SVMProblem(fitness, lambda x: (float(x[0]), float(x[1])), n_var=2, xl=low, xu=UPPER)
    res = minimize(
        problem,
        PSO(pop_size=spec.population),
        _termination(spec.iterations, spec.patience),
        seed=seed,
        save_history=True,
        callback=_Generations(on_step, spec.iterations),
    )
    C, gamma = float(res.X[0]), float(res.X[1])
    return SearchResult("pso", C, gamma, fitness(C, gamma), len(fitness.cache) - before, _history(res))


def grid_search(fitness: Fitness, spec: GridSearch, *, on_step: Progress | None = None) -> SearchResult:
    """Exhaustive grid with scikit-learn's GridSearchCV on the same folds as the other searches."""
    points = len(spec.C) * len(spec.gamma)
    if on_step is not None:
        on_step(0, points)
    search = GridSearchCV(
        svm_pipeline(1.0, 1.0),
        {"svc__C": spec.C, "svc__gamma": spec.gamma},
        cv=fitness.cv,
        n_jobs=fitness.jobs,
    )
    search.fit(fitness.X, fitness.y)
    C, gamma = float(search.best_params_["svc__C"]), float(search.best_params_["svc__gamma"])
    scores = search.cv_results_["mean_test_score"]
    if on_step is not None:
        on_step(points, points)
    return SearchResult("grid", C, gamma, float(search.best_score_), len(scores), list(np.maximum.accumulate(scores)))
