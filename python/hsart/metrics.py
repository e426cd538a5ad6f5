"""Precision-recall of loop detections (docs/contract.md section 9).

A detection is (frame t, matched frame, score); at most one per frame. Ranked
by decreasing score, a detection is a true positive iff gt[t, matched]. Recall
is over the query frames that have at least one ground-truth pair.
"""
from dataclasses import dataclass

import numpy as np


@dataclass
class Curve:
    precision: np.ndarray   # after each ranked detection
    recall: np.ndarray
    scores: np.ndarray      # the ranked scores
    true_positive: np.ndarray
    recall_at_100_precision: float
    average_precision: float
    positive_queries: int


def evaluate(detections, gt):
    """detections: iterable of (t, matched, score); gt: bool [frames, frames]. Ties in score keep frame order."""
    det = sorted(((float(s), int(t), int(m)) for t, m, s in detections), key=lambda d: (-d[0], d[1]))
    frames = set()
    for _, t, _ in det:
        if t in frames:
            raise ValueError(f"more than one detection for frame {t}")
        frames.add(t)
    positives = int(gt.any(axis=1).sum())
    tp = np.array([bool(gt[t, m]) if 0 <= m < gt.shape[1] else False for _, t, m in det], dtype=bool)
    return ranked_curve(np.array([d[0] for d in det]), tp, positives)


def ranked_curve(scores, tp, positives):
    """The curve of detections the caller has ranked (scores decreasing, ties in frame order), tp[i] whether
    the i-th is true, over `positives` positive queries; scores and tp are sequences of one length."""
    scores = np.asarray(scores, dtype=np.float64)
    tp = np.asarray(tp, dtype=bool)
    if scores.shape != tp.shape or scores.ndim != 1:
        raise ValueError(f"scores and tp must be two sequences of one length, got shapes {scores.shape}, {tp.shape}")
    cum_tp = np.cumsum(tp)
    ranks = np.arange(1, len(tp) + 1)
    precision = cum_tp / ranks if len(tp) else np.zeros(0)
    recall = cum_tp / positives if positives else np.zeros(len(tp))
    # Largest recall with no false positive: the true positives before the first false one.
    # A threshold cannot split equal scores, so stop before a score shared with the first false positive.
    r100 = 0.0
    if positives:
        first_fp = int(np.argmin(tp)) if not tp.all() else len(tp)
        cut = first_fp
        if first_fp < len(tp):
            fp_score = scores[first_fp]
            while cut > 0 and scores[cut - 1] == fp_score:
                cut -= 1
        r100 = float(cum_tp[cut - 1] / positives) if cut > 0 else 0.0
    previous = np.concatenate([[0.0], recall[:-1]]) if len(tp) else np.zeros(0)
    ap = float(np.sum(precision * (recall - previous))) if len(tp) else 0.0
    return Curve(precision, recall, scores, tp, r100, ap, positives)


def operating_point(loops, gt):
    """The decisions made at the threshold in use (docs/contract.md section 9, operating_point).

    loops: the (t, matched, score) a method reported as loop closures. Returns loops, true_loops,
    false_loops, precision (1.0 with no loop: nothing reported is wrong) and recall (true loops over
    the positive queries; 0.0 where there is none).
    """
    loops = list(loops)
    true = sum(1 for t, m, _ in loops if 0 <= m < gt.shape[1] and gt[t, m])
    positives = int(gt.any(axis=1).sum())
    return {"loops": len(loops), "true_loops": true, "false_loops": len(loops) - true,
            "precision": round(true / len(loops), 6) if loops else 1.0,
            "recall": round(true / positives, 6) if positives else 0.0}
