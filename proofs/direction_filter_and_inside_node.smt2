; Proof obligations X3-DF and X3-IN (proofs/octree-completeness.md, "The
; optimizations drop nothing that is entered"): the direction filter and the
; inside-node check, in the form the code has them.
; Code: `ForEachReachedDirection` (src/core/index/table.h): per axis k,
; from_k = -1 if box.lo_k <= cell.lo_k else 0, to_k = +1 if box.hi_k >=
; cell.hi_k else 0, and the directions d with from_k <= d_k <= to_k are
; visited; the inside-node check of `Octree::Update` (src/core/index/octree.cpp):
; every box.lo_k > U.lo_k and box.hi_k < U.hi_k (strict).
; Assumption A-BOX (test: unit:bounds contain the primitive; property G7): the
; new shape lies in its bounds `box`.
; Queries, each expected unsat:
;  (1) a point p of the new bounds in the region beyond L towards d (for
;      each axis: p_k >= hi_k if d_k = +1, p_k <= lo_k if d_k = -1) has d
;      visited: the filter never drops a direction in which a leaf can be met;
;  (2) a leaf X whose interior is disjoint from the cell L's (on some axis
;      X.hi_k <= L.lo_k or X.lo_k >= L.hi_k: distinct leaves of a tiling) meets
;      no point of bounds strictly inside L: no neighbour is needed.
(set-logic QF_LIRA)
(declare-const lo1 Real) (declare-const lo2 Real) (declare-const lo3 Real)
(declare-const hi1 Real) (declare-const hi2 Real) (declare-const hi3 Real)
(declare-const bl1 Real) (declare-const bl2 Real) (declare-const bl3 Real)
(declare-const bh1 Real) (declare-const bh2 Real) (declare-const bh3 Real)
(declare-const p1 Real) (declare-const p2 Real) (declare-const p3 Real)
(declare-const e1 Int) (declare-const e2 Int) (declare-const e3 Int)
(define-fun inbox () Bool (and (<= bl1 p1 bh1) (<= bl2 p2 bh2) (<= bl3 p3 bh3)))
(define-fun cellok () Bool (and (< lo1 hi1) (< lo2 hi2) (< lo3 hi3)))
(push)
(define-fun from1 () Int (ite (<= bl1 lo1) (- 1) 0))
(define-fun from2 () Int (ite (<= bl2 lo2) (- 1) 0))
(define-fun from3 () Int (ite (<= bl3 lo3) (- 1) 0))
(define-fun to1 () Int (ite (>= bh1 hi1) 1 0))
(define-fun to2 () Int (ite (>= bh2 hi2) 1 0))
(define-fun to3 () Int (ite (>= bh3 hi3) 1 0))
(define-fun beyond ((d Int) (p Real) (lo Real) (hi Real)) Bool
  (ite (= d 1) (>= p hi) (ite (= d (- 1)) (<= p lo) true)))
(assert (and cellok inbox))
(assert (and (<= (- 1) e1 1) (<= (- 1) e2 1) (<= (- 1) e3 1) (not (and (= e1 0) (= e2 0) (= e3 0)))))
(assert (and (beyond e1 p1 lo1 hi1) (beyond e2 p2 lo2 hi2) (beyond e3 p3 lo3 hi3)))
(assert (not (and (<= from1 e1 to1) (<= from2 e2 to2) (<= from3 e3 to3))))
(check-sat)
(pop)
(push)
(declare-const xl1 Real) (declare-const xl2 Real) (declare-const xl3 Real)
(declare-const xh1 Real) (declare-const xh2 Real) (declare-const xh3 Real)
(assert (and cellok inbox))
(assert (and (< lo1 bl1) (< bh1 hi1) (< lo2 bl2) (< bh2 hi2) (< lo3 bl3) (< bh3 hi3)))  ; strictly inside L
(assert (or (<= xh1 lo1) (>= xl1 hi1) (<= xh2 lo2) (>= xl2 hi2) (<= xh3 lo3) (>= xl3 hi3)))  ; another leaf
(assert (and (<= xl1 p1 xh1) (<= xl2 p2 xh2) (<= xl3 p3 xh3)))  ; that the new bounds meet at p
(check-sat)
(pop)
